"""Read a possibly unfinished MCAP recording (the world was killed mid-run) with the standard
Python `mcap` reader, the way a user recovers one: stream its records from the start and stop
at the first truncated one. Prints JSON: how many messages were recovered, per topic, the last
/clock time, and why reading stopped (null if the file was complete).

usage: check_partial_recording.py FILE.mcap
"""

import json
import sys

from mcap.exceptions import McapError
from mcap.reader import NonSeekingReader
from mcap_ros2.decoder import DecoderFactory


def main() -> None:
    path = sys.argv[1]
    topics: dict[str, int] = {}
    last_clock_ns = None
    decoded_clock = 0
    stopped = None
    with open(path, "rb") as f:
        reader = NonSeekingReader(f, decoder_factories=[DecoderFactory()])
        try:
            # file order (the world writes in step order); log-time order would read it all first
            for schema, channel, message, ros_msg in reader.iter_decoded_messages(log_time_order=False):
                topics[channel.topic] = topics.get(channel.topic, 0) + 1
                if channel.topic == "/clock":
                    last_clock_ns = ros_msg.clock.sec * 1_000_000_000 + ros_msg.clock.nanosec
                    decoded_clock += 1
        except (McapError, EOFError, ValueError) as e:
            stopped = f"{type(e).__name__}: {e}"
    print(
        json.dumps(
            {
                "messages": sum(topics.values()),
                "topics": topics,
                "last_clock_ns": last_clock_ns,
                "decoded_clock": decoded_clock,
                "stopped": stopped,
            }
        )
    )


if __name__ == "__main__":
    main()
