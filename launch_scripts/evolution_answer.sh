#!/usr/bin/env bash
# What the paper's protocol answers under each objective set, with the kill fraction swept: for
# `--objectives paper` and `--objectives redundancy`, and 0, 10, 20 and 30 % of the landers
# killed at step 20, the full protocol (5 runs x population 50 x 40 generations, planar model,
# seed 1), then the human design (40, D 3), the paper's evolved design (65, D 5, the human
# constants) and the chosen design scored on the held-out seeds 1001-1010 with the same kills,
# and the chosen design's constants at the paper's N = 65 (so that a dense swarm does not win by
# being dense). Writes its tables into docs/evolution.md between its markers, and its pictures:
# docs/evolution_front_SET.png (the final fronts at 10 % killed, or the first kill fraction
# swept) and docs/evolution_designs.png (coverage and minimum degree of the designs against the
# fraction killed) (--no-publish: neither). About 15 minutes on 2 cores.
#
#   launch_scripts/evolution_answer.sh [--kills "0 0.1 0.2 0.3"] [--sets "paper redundancy"] [--no-publish]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
kills="0 0.1 0.2 0.3" sets="paper redundancy" publish=1 args="$*"
while [ $# -gt 0 ]; do
  case "$1" in
    --kills) kills="$2"; shift 2 ;;
    --sets) sets="$2"; shift 2 ;;
    --no-publish) publish=0; shift ;;
    *) echo "evolution_answer.sh: unknown option $1 (allowed: --kills LIST, --sets LIST, --no-publish)" >&2; exit 2 ;;
  esac
done
(cd "$root" && cargo build --release --quiet --bin hopswarm)
hs="${CARGO_TARGET_DIR:-$root/target}/release/hopswarm"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

. "$root/launch_scripts/evolution_common.sh"

tables=""
echo "objectives,killed_percent,design,coverage,min_degree" > "$tmp/designs.csv"
front_kill="$(for kf in $kills; do echo "$kf"; done | grep -x '0.1' || echo "${kills%% *}")"
front_pct="$(python3 -c "import sys; print(f'{float(sys.argv[1]) * 100:g}')" "$front_kill")"
for set in $sets; do
  table="| killed | chosen design (N, D, C_cov, C_com) | eq (18): chosen | human (40, D 3) | paper's 65 / D 5 | chosen at N 65 | min degree: chosen / chosen at N 65 / 65, D 5 | connected seeds: same order | coverage: same order |\n|---|---|---|---|---|---|---|---|---|\n"
  for kf in $kills; do
    out="$tmp/$set-$kf"
    echo "evolution_answer.sh: $set objectives, $kf killed: the protocol" >&2
    "$hs" evolve --objectives "$set" --kill-fraction "$kf" --compare-seeds 10 --out "$out" > /dev/null 2> "$out.log" \
      || { cat "$out.log" >&2; exit 1; }
    consts="$(constants "$out/best.toml")"
    read -r d cov com <<< "$consts"
    n=$(landers_of "$out/best.toml")
    design "$tmp/paper65.toml" 65 5 1.0 0.05
    design "$tmp/chosen65.toml" 65 "$d" "$cov" "$com"
    echo "evolution_answer.sh: $set objectives, $kf killed: scoring on 1001-1010" >&2
    "$hs" score "$out/best.toml" "$tmp/paper65.toml" "$tmp/chosen65.toml" --objectives "$set" \
      --kill-fraction "$kf" --seeds 1001-1010 > "$out/score.md" 2> "$out.log" || { cat "$out.log" >&2; exit 1; }
    row=$(score_row "$out/score.md" "$kf" "$n" "$d" "$cov" "$com" "$set" "$tmp/designs.csv")
    table+="$row\n"
  done
  tables+="### \`--objectives $set\`\n\n$table\n"
done
printf "%b" "$tables"
[ "$publish" = 1 ] || exit 0
pictures=""
for set in $sets; do
  "$hs" plot "$tmp/$set-$front_kill/pareto.csv" --kind pareto --size 1400x1000 \
    --out "$root/docs/evolution_front_$set.png" > /dev/null
  pictures+="![The final fronts of the 5 runs under --objectives $set, $front_pct % killed](evolution_front_$set.png)\n\n"
done
"$hs" plot "$tmp/designs.csv" --kind designs --size 1400x600 --out "$root/docs/evolution_designs.png" > /dev/null
pictures+="![Coverage and minimum degree of the survivors against the fraction killed, each design on the held-out seeds](evolution_designs.png)\n"
commit="$(git -C "$root" describe --always --dirty 2>/dev/null || echo unknown)"
note="The full protocol (5 runs x 50 x 40, seed 1, planar, the kills at step 20) per objective set and kill \
fraction; every design then scored on the held-out seeds 1001-1010 with the same kills and the same objective set. \
\"chosen at N 65\" is the chosen design's D and constants with the paper's 65 landers. Min degree is the survivors' \
mean minimum degree; connected, on how many of the 10 seeds the survivors stayed one graph. Made $(date -u +%Y-%m-%d), \
commit $commit, by \`launch_scripts/evolution_answer.sh${args:+ $args}\`."
python3 "$root/launch_scripts/put_section.py" "$root/docs/evolution.md" evolution_answer.sh \
  "$(printf "## What each objective set answers, with the kills swept\n\n%s\n\n%b\n%b" "$note" "$tables" "$pictures")"
echo "evolution_answer.sh: tables written to docs/evolution.md" >&2
