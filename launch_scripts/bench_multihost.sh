#!/usr/bin/env bash
# Benchmarks of the swarm across hosts, run as benchmarks, not tests: steps/s of the coverage scenario with 40
# landers on one host against the same run spread over five network-namespace hosts (world,
# mothership, and the landers split over three; launch_scripts/testnet.sh): on a kernel bridge,
# on emulated links (VDE wirefilters) with 0, 1 and 10 ms added to every host's outgoing packets
# (40 landers, and 4, which leave the cores idle enough for the round trip to show whole),
# and on the bridge with packet loss on every host. Median of REPEATS runs. Needs root, nft (loss)
# and vde2 (emulated links).
# usage: launch_scripts/bench_multihost.sh [--steps K] [--repeats R] [--domain ID] [--out FILE.md]
set -euo pipefail
bench_name=bench_multihost.sh bench_domain=62 bench_steps=500
# shellcheck source=bench_common.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_common.sh" "$@"
net=hsbench
testnet() { "$root/launch_scripts/testnet.sh" "$@"; }
trap 'testnet down --name $net; rm -rf "$tmp"' EXIT
rate() { python3 -c "import json,sys; print(round(json.load(open(sys.argv[1]))['steps_per_s'], 1))" "$1"; }
ratio() { python3 -c "import sys; print(f'{float(sys.argv[1])/float(sys.argv[2]):.2f}')" "$1" "$2"; }
ms_per_step() { python3 -c "import sys; print(f'{1000/float(sys.argv[1]):.1f}')" "$1"; }

single() {
  local dir="$tmp/single-$RANDOM"
  "$root/launch_scripts/swarm.sh" "$scenario" --landers 40 --steps "$steps" --domain "$domain" --run-dir "$dir" \
    --no-build --no-record >/dev/null 2>&1
  rate "$dir/summary.json"
}
multi() { # [STEPS [LANDERS]]: world, mothership, the landers in three near-equal parts
  local dir="$tmp/multi-$RANDOM" pids=() i=0 n="${2:-40}"
  local common=(--landers "$n" --steps "${1:-$steps}" --domain "$domain" --no-build)
  local a=$(( (n + 2) / 3 )) b
  b=$(( a + (n - a + 1) / 2 ))
  for part in "world" "mothership" "landers --ids 0-$(( a - 1 ))" "landers --ids $a-$(( b - 1 ))" \
    "landers --ids $b-$(( n - 1 ))"; do
    # shellcheck disable=SC2086
    testnet exec "$i" --name "$net" -- "$root/launch_scripts/swarm.sh" "$scenario" \
      "${common[@]}" --run-dir "$dir/$i" --role $part $([ $i -eq 0 ] && echo --no-record) >/dev/null 2>&1 &
    pids+=($!); i=$((i + 1))
  done
  for p in "${pids[@]}"; do wait "$p"; done
  rate "$dir/0/summary.json"
}
repeat() { local r=() _; for _ in $(seq 1 "$repeats"); do r+=("$("$@")"); done; median "${r[@]}"; }

table="| 40 landers, $steps steps | steps/s (median of $repeats) | ms/step | baseline | ratio |\n|---|---|---|---|---|\n"
ms=$(repeat single)
table+="| one host | $ms | $(ms_per_step "$ms") | | |\n"

testnet up 5 --name "$net" --subnet 60
mb=$(repeat multi)
table+="| five hosts, kernel bridge | $mb | $(ms_per_step "$mb") | one host | $(ratio "$mb" "$ms") |\n"
for pct in 1 5; do
  for h in 0 1 2 3 4; do testnet loss "$h" "$pct" --name "$net"; done
  ml=$(repeat multi $(( steps / 10 )))
  table+="| five hosts, bridge, $pct % loss on every host ($(( steps / 10 )) steps) | $ml | $(ms_per_step "$ml") | one host | $(ratio "$ml" "$ms") |\n"
done

# every host's outgoing packets wait D ms: a step (tick out, answer back) gains one round trip,
# 2 D, where nothing else keeps the cores busy meanwhile; 4 landers show that, 40 saturate them
testnet up 5 --emulated --name "$net" --subnet 60
for n in 40 4; do
  me0=""
  for d in 0 1 10; do
    for h in 0 1 2 3 4; do testnet delay "$h" "$d" --name "$net"; done
    me=$(repeat multi "$steps" "$n")
    if [ "$d" -eq 0 ]; then
      me0=$me
      if [ "$n" -eq 40 ]; then
        table+="| five hosts, emulated links | $me | $(ms_per_step "$me") | bridge | $(ratio "$me" "$mb") |\n"
      else
        table+="| **$n landers**, five hosts, emulated links | $me | $(ms_per_step "$me") | | |\n"
      fi
    else
      gain=$(python3 -c "import sys; print(f'{1000/float(sys.argv[1]) - 1000/float(sys.argv[2]):+.1f}')" "$me" "$me0")
      table+="| $n landers, emulated, $d ms delay (round trip +$(( 2 * d )) ms; step $gain ms) | $me | $(ms_per_step "$me") | emulated, 0 ms | $(ratio "$me" "$me0") |\n"
    fi
  done
done
publish_table "Several hosts (bench_multihost.sh)" \
  "Steps per second of \`scenarios/coverage.toml\` on one host against five network-namespace hosts on this machine (kernel bridge, emulated VDE links with added delay, packet loss), each against its baseline in the same run; $steps steps per run, unrecorded, medians of $repeats runs." \
  "$table"
exit 0
