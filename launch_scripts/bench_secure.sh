#!/usr/bin/env bash
# Benchmarks of DDS Security, run as benchmarks, not tests: launch-to-step-0 time
# ("ready", the world's time from its start to step 0) and steps/s of the coverage scenario,
# open versus secure (`swarm.sh --keystore`), for 10 landers with one process each and 40
# landers in the secure default hosting (10 processes of 4) and one process each; each the
# median of REPEATS runs (one secure run of 40 one-each: its discovery does not finish),
# unrecorded.
# usage: launch_scripts/bench_secure.sh [--steps K] [--repeats R] [--domain ID] [--out FILE.md]
# Needs a quiet machine: close other work.
set -euo pipefail
bench_name=bench_secure.sh bench_domain=62
# shellcheck source=launch_scripts/bench_common.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_common.sh" "$@"
# one keystore for every run: the world, the mothership, landers 0..39 one by one and in the
# launcher's secure ranges of 4
"$bin/hopswarm" keys init "$tmp/keys" --landers 40 >/dev/null

# one run: prints "ready_s steps_per_s lost" (or "- - failed")
run() {
  local n=$1 per=$2 mode=$3 dir="$tmp/run-$RANDOM$RANDOM" sec=()
  [ "$mode" = secure ] && sec=(--keystore "$tmp/keys")
  if "$root/launch_scripts/swarm.sh" "$scenario" --landers "$n" --steps "$steps" --per-process "$per" \
      --domain "$domain" --run-dir "$dir" --no-build --no-record "${sec[@]}" >/dev/null 2>&1; then
    python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(f\"{s['ready_s']:.2f} {s['steps_per_s']:.1f} {len(s['lost'])}\")" \
      "$dir/summary.json"
  else
    echo "- - failed"
  fi
}

echo "bench_secure.sh: $(nproc) cores, $steps steps per run, $repeats repeats; this takes several minutes" >&2
table="| landers | lander processes | mode | ready (s) | steps/s | lost | failed runs |\n|---|---|---|---|---|---|---|\n"
declare -A rate=()
measure() {
  local n=$1 per=$2 mode=$3 reps=${4:-$repeats}
  repeat_runs "$n" "$per" "$mode" "$reps"
  if [ ${#ready[@]} -eq 0 ]; then
    table+="| $n | $procs | $mode | - | - | - | $failed of $reps |\n"
  else
    rate["$n-$per-$mode"]="$(median "${ready[@]}") $(median "${rates[@]}")"
    table+="| $n | $procs | $mode | $(median "${ready[@]}") | $(median "${rates[@]}") | $lost | $failed of $reps |\n"
  fi
  echo "bench_secure.sh: $n landers in $procs processes, $mode: done" >&2
}
for cfg in "10 1" "40 4"; do
  read -r n per <<<"$cfg"
  measure "$n" "$per" open
  measure "$n" "$per" secure
done
measure 40 1 open
measure 40 1 secure 1
ratios=""
for cfg in "10 1" "40 4" "40 1"; do
  read -r n per <<<"$cfg"
  if [ -n "${rate[$n-$per-open]:-}" ] && [ -n "${rate[$n-$per-secure]:-}" ]; then
    read -r ro so <<<"${rate[$n-$per-open]}"; read -r rs ss <<<"${rate[$n-$per-secure]}"
    ratios+="- $n landers, $(( (n + per - 1) / per )) processes: secure/open ready $(python3 -c "print(f'{$rs/$ro:.1f}x')"), steps/s $(python3 -c "print(f'{$ss/$so:.2f}x')")\n"
  fi
done
publish_table "DDS Security (bench_secure.sh)" \
  "Ready time (launch to step 0) and steps per second of \`scenarios/coverage.toml\`, open against secure (\`swarm.sh --keystore\`) in the same run; $steps steps per run, unrecorded, medians of $repeats runs (one secure run of 40 one-lander processes)." \
  "$table\n$ratios"
