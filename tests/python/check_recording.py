"""Decode every message of a hopswarm MCAP recording with two independent readers.

usage: check_recording.py RUN.mcap OUT.json

1. Foxglove's `mcap` + `mcap-ros2-support`: decodes each message from the ros2msg schema
   stored in the file.
2. `rosbags` (AnyReader on the bare .mcap): parses the stored .msg definitions itself and
   deserializes each CDR payload; it also parses each channel's `offered_qos_profiles`
   (rosbag2's two forms) and computes each type's RIHS01 hash from the stored definitions,
   which must be the channel's `topic_type_hash`.

Writes {"mcap_ros2": {topic: count}, "rosbags": {topic: count}, "profile": ..., "first": {...},
        "qos": {topic: [history, depth, reliability, durability] as rosbags reads them},
        "type_hash_mismatches": [topic, ...]}
and exits non-zero on the first message either reader cannot decode.
"""

import json
import sys
from pathlib import Path

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory


def with_mcap(path):
    counts, first = {}, {}
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            assert schema.encoding == "ros2msg", schema.encoding
            assert channel.message_encoding == "cdr", channel.message_encoding
            assert "offered_qos_profiles" in channel.metadata, channel.topic
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
            if channel.topic == "/swarm/metrics" and "metrics" not in first:
                first["metrics"] = {"step": decoded.step, "coverage": decoded.coverage}
            if channel.topic == "/lander_000/tick" and "tick" not in first:
                first["tick"] = {"step": decoded.step, "x": decoded.position.x, "neighbours": len(decoded.neighbours)}
    return header.profile, counts, first


def with_rosbags(path):
    from rosbags.highlevel import AnyReader

    counts, qos = {}, {}
    with AnyReader([Path(path)]) as reader:
        for conn in reader.connections:
            q = conn.ext.offered_qos_profiles[0]
            qos[conn.topic] = [q.history.name, q.depth, q.reliability.name, q.durability.name]
        for conn, _t, raw in reader.messages():
            reader.deserialize(raw, conn.msgtype)
            counts[conn.topic] = counts.get(conn.topic, 0) + 1
        hashes = {conn.msgtype: reader.typestore.hash_rihs01(conn.msgtype) for conn in reader.connections}
    return counts, qos, hashes


def type_hash_mismatches(path, hashes):
    """Channels whose `topic_type_hash` is not the hash rosbags computes for their type."""
    bad = []
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    for channel in summary.channels.values():
        schema = summary.schemas[channel.schema_id]
        if channel.metadata.get("topic_type_hash") != hashes[schema.name]:
            bad.append(f"{channel.topic}: {channel.metadata.get('topic_type_hash')!r} != {hashes[schema.name]}")
    return bad


def main():
    path, out = sys.argv[1], sys.argv[2]
    profile, m_counts, first = with_mcap(path)
    r_counts, qos, hashes = with_rosbags(path)
    bad = type_hash_mismatches(path, hashes)
    json.dump({"profile": profile, "mcap_ros2": m_counts, "rosbags": r_counts, "first": first, "qos": qos,
               "type_hash_mismatches": bad}, open(out, "w"), indent=1)
    print(f"decoded {sum(m_counts.values())} messages on {len(m_counts)} topics with mcap-ros2 and "
          f"{sum(r_counts.values())} with rosbags")


if __name__ == "__main__":
    main()
