#!/usr/bin/env python3
"""A Cyclone DDS (PyPI) subscriber for `hopswarm replay`'s test.

Usage: replay_peer.py DOMAIN OUT.json [--odom-topic TOPIC] [--timeout S] [--idle S]

Subscribes to `rt/clock` (rosgraph_msgs/msg/Clock, best effort, keep all) and to the odometry
topic (nav_msgs/msg/Odometry, reliable, volatile, keep all) with the IDL types of
cyclone_peer.py (independent of the Rust definitions), prints `ready` once the readers exist,
and records every sample with its arrival time (time.monotonic). Stops --idle seconds after the
last sample (once one arrived) or after --timeout seconds, then writes OUT.json:

    {"clock": [[stamp_ns, arrival_s], ...],
     "odom": [[stamp_ns, x_bits, y_bits, arrival_s], ...]}

Exit status: 0 with at least one sample of each topic, 3 otherwise (OUT.json still written),
2 on bad usage.
"""

import argparse
import json
import sys
import time

from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

from cyclone_peer import Clock, Odometry, f64_bits, stamp_ns


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("domain", type=int)
    ap.add_argument("out")
    ap.add_argument("--odom-topic", default="/lander_000/odom")
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--idle", type=float, default=3.0)
    args = ap.parse_args()

    dp = DomainParticipant(args.domain)
    keep_all = Policy.History.KeepAll
    clock_reader = DataReader(
        dp, Topic(dp, "rt/clock", Clock), qos=Qos(Policy.Reliability.BestEffort, keep_all)
    )
    odom_reader = DataReader(
        dp,
        Topic(dp, "rt" + args.odom_topic, Odometry),
        qos=Qos(Policy.Reliability.Reliable(duration(seconds=1)), Policy.Durability.Volatile, keep_all),
    )
    print("ready", flush=True)

    clock, odom = [], []
    start = time.monotonic()
    last = None
    while True:
        now = time.monotonic()
        got = False
        # a writer leaving delivers "invalid" samples (no data): skip them
        for s in clock_reader.take(N=1000):
            if not hasattr(s, "clock"):
                continue
            clock.append([stamp_ns(s.clock), now])
            got = True
        for s in odom_reader.take(N=1000):
            if not hasattr(s, "header"):
                continue
            odom.append([stamp_ns(s.header.stamp), f64_bits(s.pose.pose.position.x), f64_bits(s.pose.pose.position.y), now])
            got = True
        if got:
            last = now
        if now - start > args.timeout or (last is not None and now - last > args.idle):
            break
        if not got:
            time.sleep(0.001)

    with open(args.out, "w") as f:
        json.dump({"clock": clock, "odom": odom}, f)
    return 0 if clock and odom else 3


if __name__ == "__main__":
    sys.exit(main())
