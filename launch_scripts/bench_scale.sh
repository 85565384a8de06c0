#!/usr/bin/env bash
# Benchmarks of scale on one host, run as benchmarks, not tests: launch-to-step-0 time and steps/s
# of the coverage scenario, distributed,
#   - one process per lander for 10, 40, 65 and 100 landers, with plain all-to-all DDS
#     discovery (HOPSWARM_DISCOVERY=all, the baseline) and with the default scoped discovery
#     (lander participants ignore each other), and 110 landers scoped;
#   - shared processes (4 lander_node processes, one DDS participant each, one ROS 2 node per
#     lander) for 40, 65, 100 and 127 landers,
# each the median of REPEATS runs (one run for 100 one-each all-to-all: its discovery takes
# minutes).
# "Ready" is the world's time from its start to step 0 (the launcher starts it first and every
# lander process right after). A run that loses landers says how many.
# usage: launch_scripts/bench_scale.sh [--steps K] [--repeats R] [--domain ID] [--out FILE.md]
# Needs a quiet machine: close other work.
set -euo pipefail
bench_name=bench_scale.sh bench_domain=61
# shellcheck source=launch_scripts/bench_common.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_common.sh" "$@"

# one run of N landers, PER per process, with discovery DISC: prints "ready_s steps_per_s lost"
# (or "- - failed" if the run failed)
run() {
  local n=$1 per=$2 disc=$3 dir="$tmp/run-$1-$2-$RANDOM"
  if HOPSWARM_DISCOVERY="$disc" "$root/launch_scripts/swarm.sh" "$scenario" --landers "$n" --steps "$steps" --per-process "$per" \
      --domain "$domain" --run-dir "$dir" --no-build --no-record >/dev/null 2>&1; then
    python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(f\"{s['ready_s']:.2f} {s['steps_per_s']:.1f} {len(s['lost'])}\")" \
      "$dir/summary.json"
  else
    echo "- - failed"
  fi
}

echo "bench_scale.sh: $(nproc) cores, $steps steps per run, $repeats repeats; this takes several minutes" >&2
table="| landers | hosting | discovery | lander processes | ready (s) | steps/s | lost | target |\n|---|---|---|---|---|---|---|---|\n"
measure() {
  local n=$1 per=$2 label=$3 reps=$4 target=$5 disc=${6:-scoped}
  repeat_runs "$n" "$per" "$disc" "$reps"
  if [ ${#ready[@]} -eq 0 ]; then
    table+="| $n | $label | $disc | $procs | failed ($failed of $reps) | - | - | $target |\n"
  else
    table+="| $n | $label | $disc | $procs | $(median "${ready[@]}") | $(median "${rates[@]}") | $lost | $target |\n"
  fi
  echo "bench_scale.sh: $n landers, $label, $disc discovery: done" >&2
}
for n in 10 40 65; do
  measure "$n" 1 "one process each" "$repeats" "-" all
  measure "$n" 1 "one process each" "$repeats" "-" scoped
done
measure 100 1 "one process each" 1 "ready <= 30 s, >= 100 steps/s" all
measure 100 1 "one process each" "$repeats" "ready <= 30 s, >= 100 steps/s" scoped
measure 110 1 "one process each" "$repeats" "-" scoped
for n in 40 65 100; do measure "$n" $(( (n + 3) / 4 )) "shared" "$repeats" "-"; done
measure 127 32 "shared" "$repeats" ">= 100 steps/s"
publish_table "Scale on one host (bench_scale.sh)" \
  "Ready time (launch to step 0) and steps per second of \`scenarios/coverage.toml\` for 10 to 127 landers, one process per lander or shared (4 lander processes), with scoped discovery against plain all-to-all DDS discovery (\`HOPSWARM_DISCOVERY=all\`, the baseline, in the same run); $steps steps per run, unrecorded, medians of $repeats runs." \
  "$table"
exit 0
