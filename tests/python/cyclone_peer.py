#!/usr/bin/env python3
"""An independent DDS peer (Eclipse Cyclone DDS from PyPI) for the interoperability test.

Usage: cyclone_peer.py DOMAIN OUT.json [--samples N] [--timeout S] [--idle S]
                       [--odom-topic TOPIC] [--expect TOPIC ...]
                       [--participants N] [--settle S]

Joins DDS domain DOMAIN, and until it is done
  * lists every remote writer it discovers through the builtin DCPSPublication topic, as
    ROS names: DDS topic `rt/lander_000/odom` -> `/lander_000/odom`, DDS type
    `nav_msgs::msg::dds_::Odometry_` -> `nav_msgs/msg/Odometry` (writers of one topic with
    different types are listed as "A | B");
  * records the ROS graph per remote participant: which (topic, type) pairs it writes
    (builtin DCPSPublication) and reads (builtin DCPSSubscription). ros2-client's own
    `ros_discovery_info` and `/parameter_events` endpoints are listed apart, as
    "infrastructure"; any other DDS-level name (services `rq/...`, `rr/...`, plain DDS
    topics) is kept as it is in the user lists;
  * subscribes to `rt/rosout` (rcl_interfaces/msg/Log, reliable, transient local) and keeps
    every record it reads;
  * subscribes to `rt/clock` (rosgraph_msgs/msg/Clock, best effort, keep last 1) and to
    `rt/lander_000/odom` (nav_msgs/msg/Odometry, reliable, volatile, keep last 10) with IDL
    types defined here, independently of the Rust message definitions.

It prints `ready` on stdout once its readers exist, so a caller can start the swarm then.
It stops when it has N (default 20) samples of each topic, has seen every --expect topic and
at least --participants remote participants (default 0) and no new endpoint for --settle
seconds (default 1), so that the graph is complete; or when samples stopped arriving for
--idle seconds (default 5) after the first one; or after --timeout seconds (default 60).
It then writes OUT.json:

    {"topics": {"/clock": "rosgraph_msgs/msg/Clock", ...},
     "dds_topics": {"rt/clock": "rosgraph_msgs::msg::dds_::Clock_", ...},
     "dds_reader_topics": {...the same for remote readers, for diagnostics...},
     "clock_ns": [...],
     "type_hashes": {"/clock": ["RIHS01_..."], ...},
     "rosout": [{"name": "world", "level": 20, "msg": "..."}, ...],
     "odom": [{"stamp_ns": ..., "frame_id": ..., "child_frame_id": ..., "x": ..., "y": ...,
               "x_bits": ..., "y_bits": ...}, ...],
     "graph": {"<participant key>": {
         "writes": [["/lander_000/action", "lander_msgs/msg/LanderAction"], ...],
         "reads": [["/lander_000/tick", "lander_msgs/msg/LanderTick"]],
         "infrastructure_writes": [["/parameter_events", "rcl_interfaces/msg/ParameterEvent"],
                                   ["ros_discovery_info", "rmw_dds_common/msg/ParticipantEntitiesInfo"]],
         "infrastructure_reads": []}, ...}}

(each list sorted, without duplicates; ROS names for `rt/` topics, DDS names otherwise).
"type_hashes" lists, per ROS topic, the type hashes its remote writers and readers announce in
their USER_DATA QoS as rmw does ("typehash=RIHS01_...;", parsed the way
rmw_dds_common::parse_type_hash_from_user_data does: `key=value;` pairs, key "typehash"); an
endpoint without one adds "none".

Exit status: 0 with samples of both topics; 1 if no remote writer was discovered at all;
3 if writers were discovered but a topic delivered no sample (OUT.json is still written);
2 on bad usage.
"""

# No `from __future__ import annotations`: cyclonedds.idl resolves string annotations such as
# "types.int32" against the wrong `types` module.
import argparse
import json
import struct
import sys
import time
from dataclasses import dataclass

from cyclonedds.builtin import BuiltinDataReader, BuiltinTopicDcpsPublication, BuiltinTopicDcpsSubscription
from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.idl import types
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration
from ros_idl import Header, Pose, Time, Twist

# --- IDL types, as rosidl generates them for DDS (module pkg::msg::dds_, struct Name_); the
# common standard ones are in ros_idl.py ---


@dataclass
class Clock(IdlStruct, typename="rosgraph_msgs::msg::dds_::Clock_"):
    clock: Time


@dataclass
class Log(IdlStruct, typename="rcl_interfaces::msg::dds_::Log_"):
    stamp: Time
    level: types.uint8
    name: str
    msg: str
    file: str
    function: str
    line: types.uint32


@dataclass
class PoseWithCovariance(IdlStruct, typename="geometry_msgs::msg::dds_::PoseWithCovariance_"):
    pose: Pose
    covariance: types.array[types.float64, 36]


@dataclass
class TwistWithCovariance(IdlStruct, typename="geometry_msgs::msg::dds_::TwistWithCovariance_"):
    twist: Twist
    covariance: types.array[types.float64, 36]


@dataclass
class Odometry(IdlStruct, typename="nav_msgs::msg::dds_::Odometry_"):
    header: Header
    child_frame_id: str
    pose: PoseWithCovariance
    twist: TwistWithCovariance


# --- names ---


def ros_topic_name(dds_name: str) -> str | None:
    """`rt/lander_000/odom` -> `/lander_000/odom`; None for non-topic names (services, DDS-only)."""
    if dds_name.startswith("rt/"):
        return "/" + dds_name[len("rt/"):]
    return None


def ros_type_name(dds_type: str) -> str:
    """`nav_msgs::msg::dds_::Odometry_` -> `nav_msgs/msg/Odometry`; other names unchanged."""
    parts = dds_type.split("::")
    if len(parts) == 4 and parts[2] == "dds_" and parts[3].endswith("_"):
        return f"{parts[0]}/{parts[1]}/{parts[3][:-1]}"
    return dds_type


# ros2-client's own endpoints, not the application's: the graph bookkeeping of every
# participant, and the /parameter_events writer that ros2-client 0.12 gives every Node
# unconditionally (as rclcpp does).
INFRASTRUCTURE_TOPICS = ("ros_discovery_info", "rt/parameter_events")


def graph_entry(dds_topic: str, dds_type: str) -> tuple[bool, tuple[str, str]]:
    """(is infrastructure, (topic, type)) for one endpoint, with ROS names where they apply."""
    ros = ros_topic_name(dds_topic)
    return dds_topic in INFRASTRUCTURE_TOPICS, (ros if ros is not None else dds_topic, ros_type_name(dds_type))


def f64_bits(x: float) -> int:
    return struct.unpack("<Q", struct.pack("<d", x))[0]


def stamp_ns(t: Time) -> int:
    return t.sec * 1_000_000_000 + t.nanosec


def add_to_graph(graph: dict, participant: str, kind: str, dds_topic: str, dds_type: str) -> bool:
    """Record one endpoint of `participant` (`kind` "writes" or "reads"); True if it is new."""
    infra, pair = graph_entry(dds_topic, dds_type)
    lists = graph.setdefault(
        participant, {"writes": set(), "reads": set(), "infrastructure_writes": set(), "infrastructure_reads": set()}
    )
    bucket = lists[("infrastructure_" + kind) if infra else kind]
    if pair in bucket:
        return False
    bucket.add(pair)
    return True


def user_data_type_hash(qos) -> str:
    """The `typehash` value of an endpoint's USER_DATA (`key=value;` pairs), or "none"."""
    if Policy.Userdata not in qos:
        return "none"
    text = bytes(qos[Policy.Userdata].data).decode("utf-8", "replace")
    for pair in text.split(";"):
        key, _, value = pair.partition("=")
        if key == "typehash" and value:
            return value
    return "none"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("domain", type=int)
    ap.add_argument("out")
    ap.add_argument("--samples", type=int, default=20, help="stop after this many samples of each topic")
    ap.add_argument("--timeout", type=float, default=60.0, help="hard limit in seconds")
    ap.add_argument("--idle", type=float, default=5.0, help="stop this long after the last sample")
    ap.add_argument("--odom-topic", default="/lander_000/odom")
    ap.add_argument("--expect", action="append", default=[], help="ROS topic that must be discovered first")
    ap.add_argument("--participants", type=int, default=0, help="remote participants to discover first")
    ap.add_argument("--settle", type=float, default=1.0, help="and then no new endpoint for this long")
    args = ap.parse_args()
    if not 0 <= args.domain <= 232:
        print(f"cyclone_peer: domain {args.domain} out of range 0..=232", file=sys.stderr)
        return 2

    dp = DomainParticipant(args.domain)
    publications = BuiltinDataReader(dp, BuiltinTopicDcpsPublication)
    subscriptions = BuiltinDataReader(dp, BuiltinTopicDcpsSubscription)
    clock_reader = DataReader(
        dp,
        Topic(dp, "rt/clock", Clock),
        qos=Qos(Policy.Reliability.BestEffort, Policy.Durability.Volatile, Policy.History.KeepLast(1)),
    )
    # rclcpp's /rosout QoS (rcl's default: reliable, transient local, keep last 1000)
    rosout_reader = DataReader(
        dp,
        Topic(dp, "rt/rosout", Log),
        qos=Qos(
            Policy.Reliability.Reliable(duration(seconds=1)),
            Policy.Durability.TransientLocal,
            Policy.History.KeepLast(1000),
        ),
    )
    odom_dds = "rt/" + args.odom_topic.lstrip("/")
    odom_reader = DataReader(
        dp,
        Topic(dp, odom_dds, Odometry),
        qos=Qos(
            Policy.Reliability.Reliable(duration(seconds=1)),
            Policy.Durability.Volatile,
            Policy.History.KeepLast(10),
        ),
    )
    print("ready", flush=True)

    own = dp.get_guid()
    writer_types: dict[str, set[str]] = {}  # DDS topic -> DDS type names of its remote writers
    reader_types: dict[str, set[str]] = {}  # the same for remote readers (diagnostics only)
    topics: dict[str, str] = {}
    dds_topics: dict[str, str] = {}
    participants: set[str] = set()
    # participant key -> "writes" / "reads" / "infrastructure_writes" / "infrastructure_reads" -> pairs
    graph: dict[str, dict[str, set[tuple[str, str]]]] = {}
    last_endpoint = time.monotonic()
    clock_ns: list[int] = []
    type_hashes: dict[str, set[str]] = {}
    rosout: list[dict] = []
    odom: list[dict] = []
    started = time.monotonic()
    last_sample = None
    reason = "timeout"
    while True:
        for ep in publications.take(N=256):
            # Samples without data report a writer that went away (instance disposed).
            if not ep.sample_info.valid_data or ep.topic_name is None or ep.participant_key == own:
                continue
            writer_types.setdefault(ep.topic_name, set()).add(ep.type_name)
            if ros_topic_name(ep.topic_name) is not None:
                type_hashes.setdefault(ros_topic_name(ep.topic_name), set()).add(user_data_type_hash(ep.qos))
            if add_to_graph(graph, str(ep.participant_key), "writes", ep.topic_name, ep.type_name):
                last_endpoint = time.monotonic()
        for ep in subscriptions.take(N=256):
            if not ep.sample_info.valid_data or ep.topic_name is None or ep.participant_key == own:
                continue
            reader_types.setdefault(ep.topic_name, set()).add(ep.type_name)
            if ros_topic_name(ep.topic_name) is not None:
                type_hashes.setdefault(ros_topic_name(ep.topic_name), set()).add(user_data_type_hash(ep.qos))
            if add_to_graph(graph, str(ep.participant_key), "reads", ep.topic_name, ep.type_name):
                last_endpoint = time.monotonic()
        participants = set(graph)
        dds_topics = {k: " | ".join(sorted(v)) for k, v in writer_types.items()}
        topics = {
            ros_topic_name(k): " | ".join(sorted(ros_type_name(t) for t in v))
            for k, v in writer_types.items()
            if ros_topic_name(k) is not None
        }
        for s in rosout_reader.take(N=256):
            if isinstance(s, Log):
                rosout.append({"name": s.name, "level": s.level, "msg": s.msg})
        got = False
        for s in clock_reader.take(N=256):
            if isinstance(s, Clock):  # invalid samples (instance state changes) are skipped
                clock_ns.append(stamp_ns(s.clock))
                got = True
        for s in odom_reader.take(N=256):
            if isinstance(s, Odometry):
                odom.append(
                    {
                        "stamp_ns": stamp_ns(s.header.stamp),
                        "frame_id": s.header.frame_id,
                        "child_frame_id": s.child_frame_id,
                        "x": s.pose.pose.position.x,
                        "y": s.pose.pose.position.y,
                        # the IEEE-754 bits too, for an exact comparison whatever the reader's
                        # float parser does
                        "x_bits": f64_bits(s.pose.pose.position.x),
                        "y_bits": f64_bits(s.pose.pose.position.y),
                    }
                )
                got = True
        now = time.monotonic()
        if got:
            last_sample = now
        if (
            len(clock_ns) >= args.samples
            and len(odom) >= args.samples
            and all(t in topics for t in args.expect)
            and len(participants) >= args.participants
            and now - last_endpoint >= args.settle
        ):
            reason = "enough samples"
            break
        if last_sample is not None and now - last_sample > args.idle:
            reason = f"no sample for {args.idle} s"
            break
        if now - started > args.timeout:
            break
        time.sleep(0.005)

    elapsed = time.monotonic() - started
    with open(args.out, "w", encoding="utf-8") as f:
        json.dump(
            {
                "topics": dict(sorted(topics.items())),
                "dds_topics": dict(sorted(dds_topics.items())),
                "dds_reader_topics": {k: " | ".join(sorted(v)) for k, v in sorted(reader_types.items())},
                "clock_ns": clock_ns,
                "type_hashes": {k: sorted(v) for k, v in sorted(type_hashes.items())},
                "rosout": rosout,
                "odom": odom,
                "graph": {
                    key: {kind: sorted(pairs) for kind, pairs in sorted(lists.items())}
                    for key, lists in sorted(graph.items())
                },
            },
            f,
            indent=1,
        )
    print(
        f"cyclone_peer: stopped after {elapsed:.1f} s ({reason}): {len(participants)} remote participants, "
        f"{len(topics)} ROS topics, {len(clock_ns)} clock and {len(odom)} odom samples; "
        f"last new endpoint {last_endpoint - started:.1f} s after start",
        file=sys.stderr,
    )
    if len(participants) < args.participants:
        print(
            f"cyclone_peer: saw only {len(participants)} of {args.participants} expected remote participants",
            file=sys.stderr,
        )
    for name, ty in sorted(topics.items()):
        if " | " in ty:
            print(f"cyclone_peer: writers of {name} disagree on its type: {ty}", file=sys.stderr)
    if not dds_topics:
        print(
            f"cyclone_peer: discovered no remote writer on domain {args.domain} within {elapsed:.1f} s "
            "(is the swarm running on this domain? is multicast on the host's interface working?)",
            file=sys.stderr,
        )
        return 1
    missing = [t for t, n in (("rt/clock", clock_ns), (odom_dds, odom)) if not n]
    if missing:
        known = ", ".join(f"{k} [{v}]" for k, v in sorted(dds_topics.items()) if k in ("rt/clock", odom_dds))
        print(
            f"cyclone_peer: no sample received on {', '.join(missing)}; writers seen for them: {known or 'none'}",
            file=sys.stderr,
        )
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
