#!/usr/bin/env bash
# The in-process twin of this checkout against a baseline commit's, in the same run: the whole
# scenarios/castalia.toml (40 rigid-body landers, 12000 steps of 0.1 s = 20 simulated minutes)
# and scenarios/coverage.toml (planar), each run by both binaries in turn, --repeats R times
# (default 3): simulated seconds per wall second (median) and the ratio to the baseline; then,
# where valgrind is installed, the instructions of 1000 Castalia steps (callgrind), which repeat
# whatever else the machine does. `--scenarios "castalia coverage impact"` adds the whole
# scenarios/impact.toml (20 rigid-body landers, the SCI impact at 30 s, its 2000 ejecta tracers,
# 270 s after it) and the instructions of its first 600 steps (60 s after the impact). Writes its
# table into docs/benchmarks.md (--no-publish: not).
#
#   launch_scripts/bench_twin_ab.sh --baseline REV [--baseline-bin PATH] [--scenarios LIST]
#                                   [--repeats R] [--out FILE]
#
# --baseline REV is built in a temporary clone (its own target directory, several minutes);
# --baseline-bin uses a `hopswarm` binary already built from REV instead.
set -euo pipefail
bench_name=bench_twin_ab.sh
bench_domain=0
scenarios="castalia coverage" rest=()
while [ $# -gt 0 ]; do
  case "$1" in
    --scenarios) scenarios="$2"; shift 2 ;;
    *) rest+=("$1"); shift ;;
  esac
done
set -- "${rest[@]+"${rest[@]}"}"
bench_needs_baseline=1
# shellcheck source=bench_common.sh
. "$(dirname "${BASH_SOURCE[0]}")/bench_common.sh"
[ "$scenarios" = "castalia coverage" ] || bench_args="--scenarios \"$scenarios\" $bench_args"

# rate BIN SCENARIO: the run's steps per second (the twin's own count: its last line)
rate() {
  "$1" sim "$2" 2>/dev/null | sed -n 's/.* steps in \([0-9.]*\) s (\([0-9]*\) steps\/s).*/\2/p'
}
ratio() { python3 -c "import sys; print(round(float(sys.argv[1]) / float(sys.argv[2]), 3))" "$1" "$2"; }

table="| benchmark | this checkout | baseline $rev (same run) | ratio | target |\n|---|---|---|---|---|\n"
for name in $scenarios; do
  [ -f "$root/scenarios/$name.toml" ] || { echo "$bench_name: --scenarios: no scenarios/$name.toml" >&2; exit 2; }
  s="$root/scenarios/$name.toml"
  dt=$(python3 -c "import tomllib,sys; print(tomllib.load(open(sys.argv[1],'rb')).get('dynamics',{}).get('dt_s',1.0))" "$s")
  new=() old=()
  for _ in $(seq 1 "$repeats"); do
    old+=("$(rate "$baseline_bin" "$s")")
    new+=("$(rate "$bin/hopswarm" "$s")")
  done
  n=$(median "${new[@]}") o=$(median "${old[@]}")
  sn=$(python3 -c "print(round($n * $dt, 1))") so=$(python3 -c "print(round($o * $dt, 1))")
  target="-"
  [ "$name" = castalia ] && target=">= 0.8"
  [ "$name" = impact ] && target=">= 0.67 (1.5x slower at most)"
  table+="| twin, whole $name.toml: simulated s per wall s (median of $repeats) | $sn | $so | $(ratio "$n" "$o") | $target |\n"
done
if command -v valgrind >/dev/null; then
  # instructions of 1000 Castalia steps, each binary once (deterministic: one run is enough)
  # count BIN SCENARIO STEPS
  count() {
    valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" "$1" sim "$root/scenarios/$2.toml" \
      --steps "$3" >/dev/null 2>"$tmp/cg.err"
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$tmp/cg.err"
  }
  for case in "castalia 1000" "impact 600"; do
    read -r cname csteps <<< "$case"
    [[ " $scenarios " == *" $cname "* ]] || continue
    ni=$(count "$bin/hopswarm" "$cname" "$csteps") oi=$(count "$baseline_bin" "$cname" "$csteps")
    table+="| twin, $cname.toml, $csteps steps: instructions (callgrind, G) | $(python3 -c "print(round($ni / 1e9, 3))") | $(python3 -c "print(round($oi / 1e9, 3))") | $(ratio "$oi" "$ni") (baseline / this) | - |\n"
  done
fi
publish_table "The twin against a baseline commit (bench_twin_ab.sh)" \
  "Simulated seconds per wall second of the in-process twin (\`hopswarm sim\`, per-step metrics) on the whole scenario, this checkout against the baseline commit, the two binaries alternating, $repeats runs each; a ratio above 1 is faster. The instruction row is the baseline's count over this checkout's (above 1: fewer instructions now)." \
  "$table"
