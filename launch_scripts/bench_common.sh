# The shared start of bench.sh, bench_scale.sh and bench_secure.sh (sourced, with the script's
# arguments): `bench_name` and `bench_domain` (the default ROS domain) are set by the caller.
# Parses --steps K (default $bench_steps, else 1000), --repeats R (3), --domain ID ($ROS_DOMAIN_ID, else
# bench_domain), --out FILE.md; builds the binaries; sets root, bin, tmp (removed on exit),
# scenario (coverage) and median().
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
steps=${bench_steps:-1000} repeats=3 domain=${ROS_DOMAIN_ID:-$bench_domain} out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps="$2"; shift 2 ;;
    --repeats) repeats="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    *) echo "$bench_name: unknown option $1" >&2; exit 2 ;;
  esac
done
(cd "$root" && cargo build --release --quiet --bins)
bin="${CARGO_TARGET_DIR:-$root/target}/release"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
scenario="$root/scenarios/coverage.toml"

median() { python3 -c "import statistics,sys; print(statistics.median(float(x) for x in sys.argv[1:]))" "$@"; }
