#!/usr/bin/env bash
# The design search's speed, in the same run:
# 1. the paper's full planar protocol (5 runs x population 50 x 40 generations, 10 % kills,
#    10 held-out seeds) on this machine's threads, this checkout against a baseline binary,
#    --repeats R times (default 3): the search's wall time (summary.json's wall_s, median) and
#    the ratio; then, where valgrind is installed, the instructions of a reduced search (1 run x
#    population 8 x 2 generations, 1 held-out seed) by each binary (callgrind);
# 2. where the machine allows network namespaces (root), the same protocol with
#    `--workers ros` and 2 `hopswarm worker`s (1 thread each) on two test hosts of their own
#    (launch_scripts/testnet.sh), the searcher on a third, against the local search on 2 threads
#    (median of R each): the overhead per evaluation, (wall_ros - wall_local) / evaluations
#    against an evaluation's own time, wall_local x 2 threads / evaluations (target: < 10 %).
# The files of every search by this checkout must equal its first local one's, byte for byte
# (the table says whether the baseline's are too).
# Writes its table into docs/benchmarks.md (--no-publish: not).
#
#   launch_scripts/bench_evolve.sh --baseline REV [--baseline-bin PATH] [--repeats R] [--out FILE]
#
# --baseline REV is built in a temporary clone (its own target directory, several minutes);
# --baseline-bin uses a `hopswarm` binary already built from REV instead.
set -euo pipefail
bench_name=bench_evolve.sh
bench_domain=61
bench_needs_baseline=1
# shellcheck source=bench_common.sh
. "$(dirname "${BASH_SOURCE[0]}")/bench_common.sh"
hs="$bin/hopswarm"
files="generations.csv generations_by_run.csv pareto.csv finalists.csv best.toml comparison.md"

# search BIN DIR [ARGS...]: the paper's protocol into DIR; its wall_s
search() {
  local b="$1" dir="$2"
  shift 2
  rm -rf "$dir"
  "$b" evolve --out "$dir" "$@" >/dev/null 2>"$dir.err" || { cat "$dir.err" >&2; exit 1; }
  python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['wall_s'])" "$dir/summary.json"
}
# identical DIR: whether DIR's files are the reference search's
identical() {
  local f
  for f in $files; do
    cmp -s "$tmp/ref/$f" "$1/$f" || return 1
  done
}
# same DIR: DIR's files are the reference search's, or the benchmark stops
same() {
  identical "$1" || { echo "$bench_name: the files in $1 differ from the local search's" >&2; exit 1; }
}
ratio() { python3 -c "import sys; print(round(float(sys.argv[1]) / float(sys.argv[2]), 3))" "$1" "$2"; }

echo "$bench_name: the paper's protocol, $repeats x each binary" >&2
new=() old=()
for k in $(seq 1 "$repeats"); do
  old+=("$(search "$baseline_bin" "$tmp/old")")
  new+=("$(search "$hs" "$tmp/new")")
  [ "$k" = 1 ] && cp -r "$tmp/new" "$tmp/ref"
  same "$tmp/new"
done
base_same="differ from"
identical "$tmp/old" && base_same="are identical to"
n=$(median "${new[@]}") o=$(median "${old[@]}")
echo "$bench_name: local search wall s: this checkout ${new[*]}, baseline ${old[*]}" >&2
evals=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['evaluations'])" "$tmp/ref/summary.json")
table="| benchmark | this checkout | baseline $rev (same run) | ratio | target |\n|---|---|---|---|---|\n"
table+="| paper protocol ($evals evaluations), local, $(nproc) threads: search wall s (median of $repeats) | $n | $o | $(ratio "$n" "$o") | <= 1.05 |\n"
if command -v valgrind >/dev/null; then
  count() {
    valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" "$1" evolve --out "$tmp/cg" --threads 1 \
      --runs 1 --population 8 --generations 2 --compare-seeds 1 >/dev/null 2>"$tmp/cg.err"
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$tmp/cg.err"
  }
  ci_new=$(count "$hs") ci_old=$(count "$baseline_bin")
  echo "$bench_name: instructions: this checkout $ci_new, baseline $ci_old" >&2
  table+="| reduced search (1 x 8 x 2 generations, 1 held-out seed), 1 thread: instructions (callgrind) | $ci_new | $ci_old | $(ratio "$ci_new" "$ci_old") | <= 1.05 |\n"
fi

if [ "$(id -u)" = 0 ]; then
  net=hsbevo
  testnet() { "$root/launch_scripts/testnet.sh" "$@"; }
  trap 'testnet down --name "$net" >/dev/null 2>&1 || true; rm -rf "$tmp"' EXIT
  testnet up 3 --name "$net" --subnet 61 >/dev/null
  pids=()
  for h in 1 2; do
    testnet exec "$h" --name "$net" -- "$hs" worker --threads 1 --name "bench-$h" --domain "$domain" \
      >/dev/null 2>"$tmp/worker-$h.err" &
    pids+=($!)
  done
  local_w=() ros_w=()
  for _ in $(seq 1 "$repeats"); do
    local_w+=("$(search "$hs" "$tmp/local" --threads 2)")
    ros_w+=("$(testnet exec 0 --name "$net" -- bash -c "$(declare -f search); search '$hs' '$tmp/ros' --workers ros --domain $domain")")
    same "$tmp/ros"
  done
  kill "${pids[@]}" 2>/dev/null || true
  wait 2>/dev/null || true
  l=$(median "${local_w[@]}") r=$(median "${ros_w[@]}")
  read -r per_eval overhead pct < <(python3 -c "
import sys
l, r, n = float(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3])
per = l * 2 / n
over = (r - l) / n
print(round(per * 1e3, 2), round(over * 1e3, 2), round(100 * over / per, 1))" "$l" "$r" "$evals")
  table+="| paper protocol, 2 workers (1 thread each) on 2 test hosts: search wall s (median of $repeats) | $r | local, 2 threads: $l | $(ratio "$r" "$l") | - |\n"
  table+="| overhead per evaluation, ms (an evaluation: $per_eval ms) | $overhead | - | $pct % | < 10 % |\n"
else
  echo "$bench_name: not root: the --workers ros part needs network namespaces; skipped" >&2
fi

publish_table "Design search: local speed and ROS workers' overhead" \
  "The paper's planar protocol (\`hopswarm evolve\` defaults) by this checkout against baseline $rev, each binary in turn in the same run; then the same search with \`--workers ros\`, two \`hopswarm worker\` processes of 1 thread on test hosts of their own (network namespaces, launch_scripts/testnet.sh), against the local search on 2 threads. Every search's files by this checkout equal its first local one's, byte for byte (checked); the baseline's $base_same them." \
  "$table"
