#!/usr/bin/env python3
"""Independent check of hopswarm-msgs' CDR payloads and ros2msg schemas.

Usage: check_cdr.py DIR

DIR holds what `cargo run -p hopswarm-msgs --example dump_samples -- DIR`
writes: for every message type `<Type>.cdr` (encapsulation header + CDR body),
`<Type>.schema` (the full ros2msg schema text) and `expected.json`
(`{"<Type>": {"ros_name": "pkg/msg/Type", "value": {...}}}`).

For every sample this script
  1. builds a rosbags type store from the schema text alone and decodes the
     payload with it, comparing every field with the expected value,
  2. re-serializes with rosbags and requires the identical bytes,
  3. decodes with mcap_ros2 (the MCAP ROS 2 decoder) from the same schema text,
  4. for standard types, requires every definition in the schema to match
     rosbags' built-in ROS 2 Jazzy definitions field for field,
  5. requires our type hash (REP-2011 RIHS01) to be the one rosbags computes from
     the schema text, and for standard types the one of rosbags' Jazzy store.

"Standard" means a package of rosbags' Jazzy store; `lander_msgs` and
`simulation_interfaces` (a 2025 package the store does not have) are checked by
1-3 and the text half of 5.

Exit status 0 only if every sample passes.
"""

from __future__ import annotations

import dataclasses
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
from mcap_ros2._dynamic import generate_dynamic
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

CUSTOM_PACKAGE = "lander_msgs"


def in_store(name: str, store: Any) -> bool:
    """Whether `name`'s package is one of the store's."""
    package = name.split("/")[0]
    return package != CUSTOM_PACKAGE and any(k.startswith(f"{package}/") for k in store.fielddefs)


def to_plain(value: Any) -> Any:
    """Converts decoded messages (rosbags or mcap_ros2) to JSON-like values."""
    if isinstance(value, (str, bool, int, float)) or value is None:
        return value
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return [to_plain(v) for v in value.tolist()]
    if isinstance(value, (bytes, bytearray, memoryview)):
        return list(bytes(value))
    if isinstance(value, (list, tuple)):
        return [to_plain(v) for v in value]
    if dataclasses.is_dataclass(value):
        # rosbags also lists __msgtype__ and the constants (upper case in ROS 2).
        return {
            f.name: to_plain(getattr(value, f.name))
            for f in dataclasses.fields(value)
            if not f.name.startswith("__") and not f.name.isupper()
        }
    slots = getattr(type(value), "__slots__", None)
    if slots is not None:
        return {name: to_plain(getattr(value, name)) for name in slots}
    raise TypeError(f"cannot convert {type(value).__name__}")


def compare(expected: Any, actual: Any, path: str, errors: list[str]) -> None:
    """Appends a message to `errors` for every difference."""
    if isinstance(expected, dict):
        if not isinstance(actual, dict):
            errors.append(f"{path}: expected a message, got {actual!r}")
            return
        # serde_json sorts keys; field order is checked by the positional decode.
        if sorted(expected) != sorted(actual):
            errors.append(f"{path}: fields {list(actual)} != expected {sorted(expected)}")
            return
        for key in expected:
            compare(expected[key], actual[key], f"{path}.{key}", errors)
    elif isinstance(expected, list):
        if not isinstance(actual, list) or len(actual) != len(expected):
            errors.append(f"{path}: expected {len(expected)} elements, got {actual!r}")
            return
        for i, (e, a) in enumerate(zip(expected, actual)):
            compare(e, a, f"{path}[{i}]", errors)
    elif isinstance(expected, bool):
        if not isinstance(actual, bool) or actual != expected:
            errors.append(f"{path}: {actual!r} != {expected!r}")
    elif isinstance(expected, float):
        if not isinstance(actual, float) or actual != expected:
            errors.append(f"{path}: {actual!r} != {expected!r}")
    elif isinstance(expected, int):
        # serde_json writes 1.0 as 1.0, so an int here is an integer field.
        if isinstance(actual, bool) or not isinstance(actual, int) or actual != expected:
            errors.append(f"{path}: {actual!r} != {expected!r}")
    elif actual != expected:
        errors.append(f"{path}: {actual!r} != {expected!r}")


def normalize_defs(defs: Any) -> Any:
    """Makes rosbags field definitions comparable (tuples vs lists)."""
    if isinstance(defs, (list, tuple)):
        return [normalize_defs(d) for d in defs]
    return defs


def check_sample(type_name: str, entry: dict, directory: Path, jazzy: Any) -> list[str]:
    ros_name = entry["ros_name"]
    expected = entry["value"]
    payload = (directory / f"{type_name}.cdr").read_bytes()
    schema = (directory / f"{type_name}.schema").read_text(encoding="utf-8")
    errors: list[str] = []

    if payload[:4] != b"\x00\x01\x00\x00":
        errors.append(f"encapsulation header {payload[:4].hex()} is not CDR_LE 00010000")

    # 1. rosbags, type store built from our schema text only. The readers take a message name
    # (`pkg/msg/Type`, whose package resolves the text's relative names): a service's
    # `pkg/srv/Type_Request` is read as `pkg/msg/Type_Request` and given its own name back.
    as_msg = ros_name.replace("/srv/", "/msg/")
    types = {
        (ros_name if name == as_msg else name): fields
        for name, fields in get_types_from_msg(schema, as_msg).items()
    }
    store = get_typestore(Stores.EMPTY)
    store.register(types)
    message = store.deserialize_cdr(payload, ros_name)
    compare(expected, to_plain(message), "rosbags", errors)

    # 2. rosbags re-serializes to the same bytes.
    again = bytes(store.serialize_cdr(message, ros_name))
    if again != payload:
        errors.append(
            f"rosbags re-serialization differs:\n  ours   {payload.hex()}\n  rosbags {again.hex()}"
        )

    # 3. mcap_ros2 from the same schema text (it has no member for rosidl's placeholder).
    decoders = generate_dynamic(as_msg, schema)
    placeholder = {"structure_needs_at_least_one_member": 0}
    compare({} if expected == placeholder else expected, to_plain(decoders[as_msg](payload)), "mcap_ros2", errors)

    # 5. The type hash, from our schema text and (standard types) from Jazzy's definitions.
    ours = entry["type_hash"]
    theirs = store.hash_rihs01(ros_name)
    if ours != theirs:
        errors.append(f"type hash {ours} != rosbags' {theirs}")
    if in_store(ros_name, jazzy) and jazzy.hash_rihs01(ros_name) != ours:
        errors.append(f"type hash {ours} != Jazzy's {jazzy.hash_rihs01(ros_name)}")

    # 4. Standard definitions are the Jazzy ones.
    for name, definition in types.items():
        if not in_store(name, jazzy):
            continue
        reference = jazzy.fielddefs.get(name)
        if reference is None:
            errors.append(f"{name} is not in rosbags' ROS 2 Jazzy store")
        elif normalize_defs(definition) != normalize_defs(reference):
            errors.append(f"{name} differs from Jazzy:\n  ours  {definition}\n  jazzy {reference}")
    return errors


def main() -> int:
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    directory = Path(sys.argv[1])
    expected = json.loads((directory / "expected.json").read_text(encoding="utf-8"))
    jazzy = get_typestore(Stores.ROS2_JAZZY)
    passed = failed = 0
    for type_name, entry in sorted(expected.items()):
        try:
            errors = check_sample(type_name, entry, directory, jazzy)
        except Exception as exc:  # noqa: BLE001 - report any decoder failure
            errors = [f"{type(exc).__name__}: {exc}"]
        if errors:
            failed += 1
            print(f"FAIL {entry['ros_name']}")
            for error in errors:
                print(f"    {error}")
        else:
            passed += 1
            print(f"ok   {entry['ros_name']}")
    print(f"checked {passed + failed} samples")
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
