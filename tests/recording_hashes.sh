#!/usr/bin/env bash
# The refactoring guard: runs every shipped scenario (short runs) and every configuration the
# determinism tests record, distributed with the release binaries, and compares each recording
# with the digest kept in tests/data/recording_digests.jsonl (written before a redesign, with
# --write). A recording matches when every message's bytes are the same and the metadata is the
# same with renamed scenario keys mapped back to their old names (`hopswarm scenario renamed`
# lists them, `old new` a line, from core/scenario's RENAMED_KEYS).
# Anything else fails, naming the topics that moved.
#
# usage: tests/recording_hashes.sh [--write] [--only NAME] [--domain-base D]
# Takes about 10 minutes on 2 cores (the impact and Castalia runs are the determinism tests'
# full lengths). Not part of tests/run.sh: the determinism tests there already check that two
# runs repeat; this script checks that a change of code did not move a single byte.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
digests="tests/data/recording_digests.jsonl"
write=0 only="" base=180
while [ $# -gt 0 ]; do
  case "$1" in
    --write) write=1; shift ;;
    --only) only="$2"; shift 2 ;;
    --domain-base) base="$2"; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "recording_hashes.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done

# name | scenario | swarm.sh arguments (the shipped scenarios short, then the determinism tests')
configs=(
  "coverage|scenarios/coverage.toml|--steps 100"
  "hop|scenarios/hop.toml|--steps 100"
  "donut|scenarios/donut.toml|--steps 100"
  "castalia|scenarios/castalia.toml|--steps 100"
  "impact|scenarios/impact.toml|--steps 320"
  "impact_dart|scenarios/impact_dart.toml|--steps 320"
  "determinism|scenarios/coverage.toml|--landers 10 --steps 60"
  "scale_one_each|scenarios/coverage.toml|--landers 12 --steps 80"
  "scale_shared|scenarios/coverage.toml|--landers 12 --steps 80 --per-process 5"
  "replay|scenarios/coverage.toml|--landers 6 --steps 100"
  "impact_full|scenarios/impact.toml|"
  "castalia_2000|scenarios/castalia.toml|--steps 2000"
)

tests/python/setup_venv.sh
py="$root/.venv/bin/python"
# shellcheck source=../launch_scripts/cargo_features.sh
. launch_scripts/cargo_features.sh
cargo build --release --workspace --bins --quiet "${cargo_features[@]}"

renames=()
renamed="$("${CARGO_TARGET_DIR:-$root/target}/release/hopswarm" scenario renamed)"
while read -r old new; do
  [ -n "$old" ] && renames+=(--rename "$old=$new")
done <<<"$renamed"

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failed=0 i=0
[ $write -eq 1 ] && [ -z "$only" ] && : >"$tmp/new.jsonl"
for c in "${configs[@]}"; do
  IFS='|' read -r name scenario args <<<"$c"
  i=$((i + 1))
  [ -n "$only" ] && [ "$only" != "$name" ] && continue
  dir="$tmp/$name"
  # shellcheck disable=SC2086
  if ! launch_scripts/swarm.sh "$scenario" $args --domain $((base + i)) --run-dir "$dir" --no-build \
      >"$tmp/$name.out" 2>&1; then
    echo "$name: swarm.sh failed; its output:" >&2
    tail -20 "$tmp/$name.out" >&2
    failed=1
    continue
  fi
  got="$("$py" tests/python/recording_digest.py "$dir/run.mcap" "${renames[@]}")"
  line="$("$py" -c 'import json,sys; print(json.dumps({"name": sys.argv[1], "scenario": sys.argv[2], "args": sys.argv[3], "digest": json.loads(sys.argv[4])}, sort_keys=True))' \
    "$name" "$scenario" "$args" "$got")"
  if [ $write -eq 1 ]; then
    if [ -n "$only" ]; then
      "$py" - "$digests" "$line" <<'EOF'
import json, sys
path, line = sys.argv[1], json.loads(sys.argv[2])
rows = [json.loads(l) for l in open(path)] if __import__("os").path.exists(path) else []
rows = [r for r in rows if r["name"] != line["name"]] + [line]
open(path, "w").write("".join(json.dumps(r, sort_keys=True) + "\n" for r in rows))
EOF
    else
      echo "$line" >>"$tmp/new.jsonl"
    fi
    echo "$name: recorded $(echo "$got" | "$py" -c 'import json,sys; print(json.load(sys.stdin)["file"][:16])')"
    continue
  fi
  if ! "$py" - "$digests" "$line" <<'EOF'; then failed=1; fi
import json, sys
path, got = sys.argv[1], json.loads(sys.argv[2])
want = next((json.loads(l) for l in open(path) if json.loads(l)["name"] == got["name"]), None)
name = got["name"]
if want is None:
    sys.exit(print(f"{name}: no recorded digest in {path} (run with --write before the change)") or 1)
if (want["scenario"], want["args"]) != (got["scenario"], got["args"]):
    sys.exit(print(f"{name}: the digest was recorded for {want['scenario']} {want['args']}") or 1)
w, g = want["digest"], got["digest"]
if w["file"] == g["file"]:
    print(f"{name}: identical, byte for byte ({g['file'][:16]})")
    sys.exit(0)
if w["messages"] == g["messages"] and w["metadata"] == g["metadata"]:
    print(f"{name}: every message identical; the metadata identical with renamed keys mapped back")
    sys.exit(0)
moved = [t for t in sorted(set(w["topics"]) | set(g["topics"])) if w["topics"].get(t) != g["topics"].get(t)]
print(f"{name}: DIFFERS: topics {', '.join(moved) or '(none)'}; metadata {'same' if w['metadata'] == g['metadata'] else 'differs'}")
sys.exit(1)
EOF
done
if [ $write -eq 1 ] && [ -z "$only" ]; then
  [ $failed -eq 0 ] || { echo "recording_hashes.sh: not written (a run failed)" >&2; exit 1; }
  mv "$tmp/new.jsonl" "$digests"
  echo "wrote $digests"
fi
exit $failed
