#!/usr/bin/env bash
# The world's simulation services (simulation_interfaces) as benchmarks, in the same run:
#   1. steps/s of a 40-lander distributed run (scenarios/coverage.toml, one process per lander,
#      not recorded) with this checkout, whose world serves the services (idle: nobody calls),
#      and with a baseline checkout without them, alternating, median of --repeats; the ratio
#      (target: at most 5 % slower);
#      and the same run of this checkout while the client below asks for 4 landers' states
#      (GetEntitiesStates) call after call;
#   2. StepSimulation of 1 step while paused, 40 landers: the round trip from an independent
#      client (Cyclone DDS from PyPI, tests/python/sim_client.py, rmw_cyclonedds' convention)
#      over --calls calls (default 200): median and p99 (targets: 20 ms and 100 ms on 2 cores).
# Writes its table into docs/benchmarks.md (--no-publish: not).
#
#   launch_scripts/bench_sim.sh (--baseline REV | --baseline-dir DIR) [--steps K] [--repeats R]
#                               [--calls N] [--domain ID] [--out FILE] [--no-publish]
#
# --baseline REV is cloned and built (all binaries, its own target directory: several minutes);
# --baseline-dir DIR is a checkout of the baseline whose target/release binaries are built.
# Needs the test venv (tests/python/setup_venv.sh) and a quiet machine.
set -euo pipefail
bench_name=bench_sim.sh bench_domain=61 bench_steps=600
calls=200 base_dir="" base_rev="" rest=()
while [ $# -gt 0 ]; do
  case "$1" in
    --calls) calls="$2"; shift 2 ;;
    --baseline-dir) base_dir="$2"; shift 2 ;;
    --baseline) base_rev="$2"; shift 2 ;;
    *) rest+=("$1"); shift ;;
  esac
done
set -- "${rest[@]+"${rest[@]}"}"
# shellcheck source=bench_common.sh
. "$(dirname "${BASH_SOURCE[0]}")/bench_common.sh"
case "$calls" in ''|*[!0-9]*|0) echo "$bench_name: --calls $calls must be a positive integer" >&2; exit 2 ;; esac
if [ -n "$base_rev" ]; then
  base_dir="$tmp/base"
  git clone --quiet --no-checkout "$root" "$base_dir"
  git -C "$base_dir" checkout --quiet "$base_rev"
  echo "$bench_name: building the baseline $base_rev (its own target directory)" >&2
  (cd "$base_dir" && cargo build --release --quiet --bins "${cargo_features[@]}")
fi
[ -n "$base_dir" ] || { echo "$bench_name: --baseline REV or --baseline-dir DIR is required" >&2; exit 2; }
[ -x "$base_dir/target/release/world_node" ] && [ -x "$base_dir/launch_scripts/swarm.sh" ] \
  || { echo "$bench_name: --baseline-dir $base_dir has no built target/release/world_node" >&2; exit 2; }
rev="$(git -C "$base_dir" rev-parse --short HEAD)"
python="$root/.venv/bin/python"
[ -x "$python" ] || { echo "$bench_name: no test venv (run tests/python/setup_venv.sh)" >&2; exit 2; }
bench_args="$bench_args --calls $calls"

# rate SWARM_SH [polled]: one 40-lander run's steps/s; "polled": with the client asking for every
# entity's state all along (its calls answered in the file $tmp/polls)
rate() {
  local dir="$tmp/run-$RANDOM"
  "$1" "$scenario" --landers 40 --steps "$steps" --per-process 1 --no-record --domain "$domain" \
    --run-dir "$dir" --no-build >/dev/null 2>&1 &
  local swarm=$!
  if [ "${2:-}" = polled ]; then
    "$python" "$root/tests/python/sim_client.py" "$domain" "$dir.json" --timeout 600 features 'poll:600:^lander_00[0-3]$' 2>/dev/null || true
    python3 -c "import json,sys; c=json.load(open(sys.argv[1]))['calls']; print(len(c[-1]['ms']))" "$dir.json" >>"$tmp/polls"
  fi
  wait "$swarm"
  python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['steps_per_s'])" "$dir/summary.json"
}

echo "$bench_name: $(nproc) cores; 40 landers, $steps steps, $repeats repeats against $rev; $calls StepSimulation calls" >&2
ours=() theirs=() polled=()
for _ in $(seq 1 "$repeats"); do
  ours+=("$(rate "$root/launch_scripts/swarm.sh")")
  theirs+=("$(rate "$base_dir/launch_scripts/swarm.sh")")
  polled+=("$(rate "$root/launch_scripts/swarm.sh" polled)")
done
a=$(median "${ours[@]}") b=$(median "${theirs[@]}") c=$(median "${polled[@]}")
ratio=$(python3 -c "import sys; print(round(float(sys.argv[1]) / float(sys.argv[2]), 3))" "$a" "$b")
ratio_polled=$(python3 -c "import sys; print(round(float(sys.argv[1]) / float(sys.argv[2]), 3))" "$c" "$b")
calls_per_run=$(median $(cat "$tmp/polls"))

# StepSimulation(1) while paused, then played to the end
dir="$tmp/latency"
"$root/launch_scripts/swarm.sh" "$scenario" --landers 40 --steps $((calls + 20)) --per-process 1 --no-record \
  --domain "$domain" --run-dir "$dir" --no-build --start-paused >/dev/null 2>&1 &
swarm=$!
"$python" "$root/tests/python/sim_client.py" "$domain" "$tmp/latency.json" --timeout 300 features "latency:$calls" \
  set:playing 2>/dev/null
wait "$swarm"
read -r med p99 worst < <(python3 - "$tmp/latency.json" <<'EOF'
import json, sys
calls = json.load(open(sys.argv[1]))["calls"]
ms = sorted(next(c for c in calls if c["call"].startswith("latency"))["ms"])
p99 = ms[min(len(ms) - 1, int(0.99 * len(ms)))]
print(f"{ms[len(ms) // 2]:.1f} {p99:.1f} {ms[-1]:.1f}")
EOF
)

table="| benchmark | this checkout | baseline $rev (same run) | ratio | target |\n|---|---|---|---|---|\n"
table+="| steps/s, 40 landers distributed, services served (idle) | $a | $b (no services) | $ratio | >= 0.95 |\n"
table+="| the same, a client asking for 4 landers' states all along ($calls_per_run calls a run) | $c | $b (no services) | $ratio_polled | - |\n"
table+="| StepSimulation(1) round trip while paused, 40 landers, $calls calls: median | $med ms | - | - | <= 20 ms |\n"
table+="| the same: p99 (slowest) | $p99 ms ($worst ms) | - | - | <= 100 ms |\n"
publish_table "Simulation services (bench_sim.sh)" \
  "Steps/s of the same 40-lander run (one process per lander, not recorded) with this checkout's world, which serves the simulation_interfaces services, and with the baseline's, alternating, median of $repeats, and with this checkout's while the Cyclone DDS client of tests/python/sim_client.py calls GetEntitiesStates (4 landers) call after call; then the round trip of StepSimulation(1) from the Cyclone DDS client of tests/python/sim_client.py while the 40-lander run is paused." \
  "$table"
