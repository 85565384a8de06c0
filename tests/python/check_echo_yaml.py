"""Compare hopswarm's `ros2 topic echo` YAML with what ros2cli would print, built independently.

usage: check_echo_yaml.py RUN.mcap RUST.jsonl
       check_echo_yaml.py scalars HOPSWARM_YAML   (the differential check of strings and floats)

RUST.jsonl holds {"topic", "index", "yaml"} lines (tests/src/bin/hopswarm_yaml.rs: the
index-th message of the topic as `hopswarm topic echo` prints it). For each, this script
decodes the same message with Foxglove's `mcap-ros2-support` (from the ros2msg schema in the
file), gives its fields the Python types rclpy would (`byte` as a one-byte `bytes`, `uint8[]`
as a list of ints, `float32` as a Python float), converts it as
`rosidl_runtime_py.convert.message_to_ordereddict` does (truncation at 128) and dumps it as
`message_to_yaml` does: PyYAML, block style, `allow_unicode=True, width=sys.maxsize`, with
ros2's OrderedDict representer. Exits 1 on the first difference, printing both.
"""

import json
import re
import sys
from collections import OrderedDict

import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

TRUNCATE = 128  # ros2topic.verb.echo.DEFAULT_TRUNCATE_LENGTH
PRIMITIVES = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
              "int32", "uint32", "int64", "uint64", "string", "wstring"}


def represent_ordereddict(dumper, data):
    # rosidl_runtime_py.convert.__represent_ordereddict
    items = [(dumper.represent_data(k), dumper.represent_data(v)) for k, v in data.items()]
    return yaml.nodes.MappingNode("tag:yaml.org,2002:map", items)


yaml.add_representer(OrderedDict, represent_ordereddict)


def parse_schema(root, text):
    """{ "pkg/Type": [(field type, is_array, name), ...] } from a ros2msg schema."""
    sections, name, lines = {}, root, []
    for line in text.split("\n"):
        if line.startswith("=" * 80):
            sections[name], lines = lines, []
            continue
        if line.startswith("MSG: "):
            name = line[5:].strip()
            continue
        lines.append(line)
    sections[name] = lines
    defs = {}
    for type_name, body in sections.items():
        pkg = type_name.split("/")[0]
        fields = []
        for raw in body:
            line = raw.split("#")[0].strip()
            if not line:
                continue
            type_token, rest = line.split(None, 1)
            if "=" in rest.split()[0] or re.match(r"^\w+\s*=", rest):
                continue  # a constant
            base = re.sub(r"\[.*\]$", "", type_token)
            is_array = type_token.endswith("]")
            if base not in PRIMITIVES:
                if base == "Header":
                    base = "std_msgs/Header"
                elif "/" not in base:
                    base = f"{pkg}/{base}"
                base = base.replace("/msg/", "/")
            fields.append((base, is_array, rest.split()[0]))
        defs[type_name.replace("/msg/", "/")] = fields
    return defs


def rclpy_value(value, base, is_array, defs):
    """The value as rclpy holds it."""
    if is_array:
        if base in ("uint8", "byte") and isinstance(value, (bytes, bytearray)):
            return bytes(value) if base == "byte" else list(value)
        return [rclpy_value(v, base, False, defs) for v in value]
    if base == "byte":
        return bytes([value]) if isinstance(value, int) else value
    if base in PRIMITIVES:
        return value
    return OrderedDict((name, rclpy_value(getattr(value, name), t, a, defs)) for t, a, name in defs[base])


def convert(value):
    """rosidl_runtime_py.convert._convert_value with truncate_length=128."""
    if isinstance(value, bytes):
        if len(value) > TRUNCATE:
            return "".join(chr(c) for c in value[:TRUNCATE]) + "..."
        return "".join(chr(c) for c in value)
    if isinstance(value, str):
        return value[:TRUNCATE] + "..." if len(value) > TRUNCATE else value
    if isinstance(value, list):
        if len(value) > TRUNCATE:
            return [convert(v) for v in value[:TRUNCATE]] + ["..."]
        return [convert(v) for v in value]
    if isinstance(value, OrderedDict):
        return OrderedDict((k, convert(v)) for k, v in value.items())
    return value


def scalars(helper):
    """Strings that exercise YAML's plain, quoted and escaped forms and its implicit types
    (fixed ones, then 3000 random ones from a seeded mix of digits, signs, indicators and
    non-ASCII), and floats across every magnitude: hopswarm's document for each must be
    PyYAML's. Strings with line breaks are left out (hopswarm double-quotes them where PyYAML
    folds them; its messages carry none)."""
    import random
    import struct
    import subprocess

    fixed = ["", "map", "true", "No", "~", "null", "0", "12", "-7", "+1", "0x1f", "0o7", "0b101", "1_000",
             "1:30", "190:20:30", "3.5", "-.5", "+.", ".", "._5", ".5", "1e5", "1.0e+5", "1.0e5", ".inf",
             "-.Inf", ".NaN", "2026-12-20", "2026-12-2", "2026-12-20_run", "2001-12-14t21:59:43.10-05:00",
             "2001-12-14 21:59:43.10 -5", "a: b", "a:b", "x #y", "x#y", "#x", "- x", "-x", "? x", ":x", " x",
             "x ", "it's", "'q'", '"dq"', "...", "---", "--", "*", "&a", "!t", "%p", "@a", "`b", "|", ">",
             "{a}", "[a]", ",a", "a,b", "=", "<<", "é", "中文", "\u00a0x", "\x07", "\t", "a\tb", "\x7f",
             "\ufeff", "\ufffe", "\U0001F600", "lander_003/base_link", "world_node: lockstep"]
    rng = random.Random(20261220)
    alphabet = list("0123456789.-+_:#eExXTtZ'\" abB/~<=!&*|>%@`,[]{}?") + ["é", "中", "\u00a0", "\t", "\x07", "\ufeff"]
    corpus = fixed + ["".join(rng.choice(alphabet) for _ in range(rng.randint(1, 8))) for _ in range(3000)]
    floats = [0.0, -0.0, 1.0, 0.1, 1e-4, 1e-5, 1.5e-7, 1e16, 9999999999999998.0, 123456789.125, 2.5e300, 5e-324]
    floats += [struct.unpack("<d", struct.pack("<Q", rng.getrandbits(64)))[0] for _ in range(3000)]
    floats = [f for f in floats if f == f and abs(f) != float("inf")]
    items = corpus + floats
    wire = corpus + [{"f64_bits": str(struct.unpack("<Q", struct.pack("<d", f))[0])} for f in floats]
    out = subprocess.run([helper, "--scalars"], input=json.dumps(wire), capture_output=True, text=True, check=True)
    got = json.loads(out.stdout)
    bad = [(i, g, yaml.dump(i, allow_unicode=True, width=sys.maxsize)) for i, g in zip(items, got)
           if g != yaml.dump(i, allow_unicode=True, width=sys.maxsize)]
    for item, g, want in bad[:20]:
        print(f"{item!r}: hopswarm {g!r}, PyYAML {want!r}", file=sys.stderr)
    if bad:
        sys.exit(1)
    print(f"{len(corpus)} strings and {len(floats)} floats: the same YAML as PyYAML's")


def main():
    if sys.argv[1] == "scalars":
        return scalars(sys.argv[2])
    path, rust_path = sys.argv[1], sys.argv[2]
    want = {}
    for line in open(rust_path):
        e = json.loads(line)
        want[(e["topic"], e["index"])] = e["yaml"]
    seen, checked = {}, 0
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for schema, channel, _message, decoded in reader.iter_decoded_messages():
            i = seen.get(channel.topic, 0)
            seen[channel.topic] = i + 1
            key = (channel.topic, i)
            if key not in want:
                continue
            root = schema.name.replace("/msg/", "/")
            defs = parse_schema(root, schema.data.decode())
            d = convert(rclpy_value(decoded, root, False, defs))
            got = yaml.dump(d, allow_unicode=True, width=sys.maxsize, default_flow_style=False)
            if got != want[key]:
                print(f"{channel.topic} message {i}: hopswarm and PyYAML differ", file=sys.stderr)
                for a, b in zip(want[key].splitlines(), got.splitlines()):
                    if a != b:
                        print(f"  hopswarm: {a!r}\n  PyYAML:   {b!r}", file=sys.stderr)
                        break
                sys.exit(1)
            checked += 1
    missing = set(want) - {(t, i) for t, n in seen.items() for i in range(n)}
    if missing:
        print(f"not in the recording: {sorted(missing)}", file=sys.stderr)
        sys.exit(1)
    print(f"{checked} messages on {len(seen)} topics: the same YAML as ros2 topic echo's PyYAML dump")


if __name__ == "__main__":
    main()
