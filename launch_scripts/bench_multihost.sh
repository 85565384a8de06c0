#!/usr/bin/env bash
# Benchmarks of issue 8, run as benchmarks, not tests: steps/s of the coverage scenario with 40
# landers on one host against the same run spread over five network-namespace hosts (world,
# mothership, and the landers split over three; launch_scripts/testnet.sh), and the multi-host
# run with packet loss on every host. Median of REPEATS runs. Needs root (and nft for loss).
# usage: launch_scripts/bench_multihost.sh [--steps K] [--repeats R] [--out FILE.md]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
steps=500 repeats=3 out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps="$2"; shift 2 ;;
    --repeats) repeats="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    *) echo "bench_multihost.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
(cd "$root" && cargo build --release --quiet --bins)
tmp="$(mktemp -d)"
net=hsbench
trap '"$root/launch_scripts/testnet.sh" down --name $net; rm -rf "$tmp"' EXIT
scenario="$root/scenarios/coverage.toml"
median() { python3 -c "import statistics,sys; print(statistics.median(float(x) for x in sys.argv[1:]))" "$@"; }
rate() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['steps_per_s'])" "$1"; }

single() {
  local dir="$tmp/single-$RANDOM"
  "$root/launch_scripts/swarm.sh" "$scenario" --landers 40 --steps "$steps" --domain 62 --run-dir "$dir" \
    --no-build --no-record >/dev/null 2>&1
  rate "$dir/summary.json"
}
multi() {
  local dir="$tmp/multi-$RANDOM" pids=() i=0
  local common=(--landers 40 --steps "$steps" --domain 63 --no-build)
  for part in "world" "mothership" "landers --ids 0-13" "landers --ids 14-26" "landers --ids 27-39"; do
    # shellcheck disable=SC2086
    "$root/launch_scripts/testnet.sh" exec "$i" --name "$net" -- "$root/launch_scripts/swarm.sh" "$scenario" \
      "${common[@]}" --run-dir "$dir/$i" --role $part $([ $i -eq 0 ] && echo --no-record) >/dev/null 2>&1 &
    pids+=($!); i=$((i + 1))
  done
  for p in "${pids[@]}"; do wait "$p"; done
  rate "$dir/0/summary.json"
}

"$root/launch_scripts/testnet.sh" up 5 --name "$net" --subnet 60
table="| 40 landers | steps/s (median of $repeats) | baseline: one host | ratio |\n|---|---|---|---|\n"
s=() m=()
for _ in $(seq 1 "$repeats"); do s+=("$(single)"); m+=("$(multi)"); done
ms=$(median "${s[@]}") mm=$(median "${m[@]}")
ratio() { python3 -c "import sys; print(f'{float(sys.argv[1])/float(sys.argv[2]):.2f}')" "$1" "$2"; }
table+="| one host | $ms | | |\n| five namespace hosts | $mm | $ms | $(ratio "$mm" "$ms") |\n"
for pct in 1 5; do
  for h in 0 1 2 3 4; do "$root/launch_scripts/testnet.sh" loss "$h" "$pct" --name "$net"; done
  l=()
  for _ in $(seq 1 "$repeats"); do l+=("$(steps=$(( steps / 10 )) multi)"); done
  ml=$(median "${l[@]}")
  table+="| five hosts, $pct % loss on every host ($(( steps / 10 )) steps) | $ml | $ms | $(ratio "$ml" "$ms") |\n"
done
printf "%b" "$table"
[ -n "$out" ] && printf "%b" "$table" > "$out"
exit 0
