#!/usr/bin/env bash
# Benchmarks of the distributed swarm and the twin, run as benchmarks (not tests), each against its baseline in the same run:
#   1. launch-to-step-0 and steps/s, one process per lander, for 10, 40 and 65 landers;
#   2. the in-process twin on the same 40-lander scenario, and distributed/in-process ratio;
#   3. recording on versus off (40 landers), alternating, median of REPEATS.
# usage: launch_scripts/bench.sh [--steps K] [--repeats R] [--domain ID] [--out FILE.md]
# Prints a markdown table (and writes it to --out). Needs a quiet machine: close other work.
set -euo pipefail
bench_name=bench.sh bench_domain=60
# shellcheck source=launch_scripts/bench_common.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_common.sh" "$@"

# one distributed run; prints "ready_s steps_per_s". Ready is the time from the launch (the
# world's start: the launcher starts it first) to step 0, every node matched.
run() {
  local n=$1 k=$2 rec=$3 dir="$tmp/run-$n-$RANDOM"
  "$root/launch_scripts/swarm.sh" "$scenario" --landers "$n" --steps "$k" --per-process 1 --domain "$domain" \
    --run-dir "$dir" --no-build $rec >/dev/null 2>&1
  python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(f\"{s['ready_s']:.2f} {s['steps_per_s']:.1f}\")" \
    "$dir/summary.json"
}

echo "bench.sh: $(nproc) cores, $steps steps per run, $repeats repeats; this takes a few minutes" >&2
table="| benchmark | value | baseline (same run) | ratio | target |\n|---|---|---|---|---|\n"

# 2. the in-process twin first (quiet machine), best of 5
twin_out=$("$bin/hopswarm" sim "$scenario" --steps "$steps" --repeat 5)
twin_full=$(echo "$twin_out" | sed -n 's/.*best \([0-9]*\) steps\/s with per-step metrics.*/\1/p')
twin=$(echo "$twin_out" | sed -n 's/.*metrics, \([0-9]*\) steps\/s fast path.*/\1/p')

declare -A ready rate
for n in 10 40 65; do
  r=() s=()
  for _ in $(seq 1 "$repeats"); do
    read -r a b < <(run "$n" "$steps" --no-record)
    r+=("$a"); s+=("$b")
  done
  ready[$n]=$(median "${r[@]}"); rate[$n]=$(median "${s[@]}")
  echo "bench.sh: $n landers: ready ${ready[$n]} s, ${rate[$n]} steps/s (median of $repeats)" >&2
done

on=() off=()
for _ in $(seq 1 "$repeats"); do
  read -r _ b < <(run 40 "$steps" ""); on+=("$b")
  read -r _ b < <(run 40 "$steps" --no-record); off+=("$b")
done
rate_on=$(median "${on[@]}"); rate_off=$(median "${off[@]}")

ratio() { python3 -c "import sys; print(f'{float(sys.argv[1])/float(sys.argv[2]):.3f}')" "$1" "$2"; }
for n in 10 40 65; do
  tgt="-"; [ "$n" = 40 ] && tgt=">= 200 steps/s"
  table+="| $n landers, process per lander: steps/s | ${rate[$n]} | - | - | $tgt |\n"
  tgt="-"; [ "$n" = 65 ] && tgt="<= 15 s"
  table+="| $n landers: ready, launch to step 0 (s) | ${ready[$n]} | - | - | $tgt |\n"
done
table+="| in-process twin, 40 landers, fast path: steps/s | $twin | - | - | >= 20000 |\n"
table+="| in-process twin, 40 landers, per-step metrics: steps/s | $twin_full | - | - | - |\n"
table+="| distributed / in-process speed (40) | ${rate[40]} | $twin | $(ratio "${rate[40]}" "$twin") | - |\n"
overhead=$(python3 -c "import sys; print(f'{(1-float(sys.argv[1])/float(sys.argv[2]))*100:.1f} %')" "$rate_on" "$rate_off")
table+="| recording on vs off (40): steps/s | $rate_on | $rate_off | $(ratio "$rate_on" "$rate_off") (overhead $overhead) | overhead <= 5 % |\n"
publish_table "The distributed swarm and the twin (bench.sh)" \
  "Steps per second and ready time (launch to step 0) of \`scenarios/coverage.toml\` with one process per lander, the in-process twin on the same scenario, and recording on against off; $steps steps per run, medians of $repeats runs, the twin the best of 5." \
  "$table"
exit 0
