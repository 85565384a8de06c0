# The shared start of bench.sh, bench_scale.sh and bench_secure.sh (sourced, with the script's
# arguments): `bench_name` and `bench_domain` (the default ROS domain) are set by the caller.
# Parses --steps K (default $bench_steps, else 1000), --repeats R (3), --domain ID ($ROS_DOMAIN_ID, else
# bench_domain), --out FILE.md, --no-publish (leave docs/benchmarks.md alone), --baseline REV and
# --baseline-bin PATH (required and resolved when the caller sets bench_needs_baseline=1); builds the
# binaries; sets root, bin, tmp (removed on exit), scenario (coverage), median() and publish_table().
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bench_args="$*"
steps=${bench_steps:-1000} repeats=3 domain=${ROS_DOMAIN_ID:-$bench_domain} out="" publish=1
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps="$2"; shift 2 ;;
    --repeats) repeats="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --no-publish) publish=0; shift ;;
    --baseline|--baseline-bin) [ "${bench_needs_baseline:-0}" = 1 ] || { echo "$bench_name: unknown option $1" >&2; exit 2; }
      if [ "$1" = --baseline ]; then baseline="$2"; else baseline_bin="$2"; fi
      shift 2 ;;
    *) echo "$bench_name: unknown option $1" >&2; exit 2 ;;
  esac
done
if [ "${bench_needs_baseline:-0}" = 1 ] && [ -z "${baseline:-}" ]; then
  echo "$bench_name: --baseline REV is required (the commit to compare with)" >&2
  exit 2
fi
# shellcheck source=cargo_features.sh
. "$root/launch_scripts/cargo_features.sh"
(cd "$root" && cargo build --release --quiet --bins "${cargo_features[@]}")
bin="${CARGO_TARGET_DIR:-$root/target}/release"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
scenario="$root/scenarios/coverage.toml"

# with bench_needs_baseline=1 (--baseline REV [--baseline-bin PATH]): `rev`, the baseline's short
# commit, and `baseline_bin`, its `hopswarm` (built in a temporary clone with its own target
# directory, several minutes, unless --baseline-bin names one already built from REV)
if [ "${bench_needs_baseline:-0}" = 1 ]; then
  rev="$(git -C "$root" rev-parse --short "$baseline")"
  if [ -z "${baseline_bin:-}" ]; then
    git clone --quiet --no-checkout "$root" "$tmp/base"
    git -C "$tmp/base" checkout --quiet "$rev"
    echo "$bench_name: building the baseline $rev (its own target directory)" >&2
    (cd "$tmp/base" && CARGO_TARGET_DIR="$tmp/base/target" cargo build --release --quiet --bin hopswarm)
    baseline_bin="$tmp/base/target/release/hopswarm"
  fi
  [ -x "$baseline_bin" ] || { echo "$bench_name: --baseline-bin $baseline_bin is not an executable" >&2; exit 2; }
fi

# repeat_runs N PER ARG REPS: REPS runs of the script's `run N PER ARG` (which prints "ready_s
# steps_per_s lost", or "- - failed"): their ready times and rates in the arrays `ready` and
# `rates`, the most landers a run lost in `lost`, the failed runs in `failed`, and `procs`, the
# lander processes of N landers PER each.
repeat_runs() {
  local n=$1 per=$2 arg=$3 reps=$4 a b c
  ready=() rates=() lost=0 failed=0 procs=$(( ($1 + $2 - 1) / $2 ))
  for _ in $(seq 1 "$reps"); do
    read -r a b c < <(run "$n" "$per" "$arg")
    if [ "$c" = failed ]; then failed=$((failed + 1)); continue; fi
    ready+=("$a"); rates+=("$b"); lost=$((lost > c ? lost : c))
  done
}

median() { python3 -c "import statistics,sys; print(round(statistics.median(float(x) for x in sys.argv[1:]), 2))" "$@"; }

# publish_table TITLE NOTE TABLE: print the markdown TABLE (escapes as printf %b), write it to
# --out FILE if given, and put it into docs/benchmarks.md between this script's markers (the
# section is replaced, or appended the first time) under the heading TITLE, with NOTE (what is
# measured against what), the date, the machine and the command that measured it. Nothing in that
# file's tables is typed by hand.
publish_table() {
  local title="$1" note="$2" table
  table="$(printf "%b" "$3")"
  printf "%s\n" "$table"
  [ -n "$out" ] && printf "%s\n" "$table" > "$out"
  [ "$publish" = 1 ] || return 0
  local cpu commit
  cpu="$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo 2>/dev/null | head -1)"
  commit="$(git -C "$root" describe --always --dirty 2>/dev/null || echo unknown)"
  local command="launch_scripts/$bench_name $bench_args"
  python3 "$root/launch_scripts/put_section.py" "$root/docs/benchmarks.md" "$bench_name" "$(printf \
    '## %s\n\n%s\n\nMeasured %s on %s cores (%s), commit %s, by `%s`.\n\n%s' "$title" "$note" \
    "$(date -u +%Y-%m-%d)" "$(nproc)" "${cpu:-unknown CPU}" "$commit" "${command%"${command##*[! ]}"}" "$table")"
  echo "$bench_name: table written to docs/benchmarks.md" >&2
}
