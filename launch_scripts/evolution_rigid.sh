#!/usr/bin/env bash
# The design search on the rigid-body model on Castalia (`--model rigid_body --scenario
# scenarios/castalia.toml`: 1200 s of thruster hops, 0.1 s control steps, 20 substeps), scaled
# from the paper's 5 runs x 50 x 40 to fit the time (default 2 runs x population 16 x 8
# generations, about 75 minutes on 2 cores), 10 % of the landers killed at step 20, one
# objective set (default redundancy). Then the human design (40, D 3), the paper's 65 / D 5, the
# chosen design and the chosen constants at N 65, scored on held-out seeds with the kill
# fraction swept, as evolution_answer.sh does for the planar model. The search runs in DIR
# (default runs/evolve-rigid) and continues from its checkpoint when DIR has one: stop it
# (Ctrl-C), run the script again with the same flags; a checkpoint of another build (the script
# rebuilds first) or other flags is refused. Writes its table into docs/evolution.md between its
# markers and its pictures docs/evolution_front_rigid.png and docs/evolution_designs_rigid.png
# (--no-publish: neither).
#
#   launch_scripts/evolution_rigid.sh [--runs R] [--population P] [--generations G]
#       [--objectives SET] [--held-out "1001-1002"] [--kills "0 0.1 0.2 0.3"] [--dir DIR] [--no-publish]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
runs=2 population=16 generations=8 set=redundancy held_out="1001-1002" kills="0 0.1 0.2 0.3"
dir="$root/runs/evolve-rigid" publish=1 args="$*"
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --population) population="$2"; shift 2 ;;
    --generations) generations="$2"; shift 2 ;;
    --objectives) set="$2"; shift 2 ;;
    --held-out) held_out="$2"; shift 2 ;;
    --kills) kills="$2"; shift 2 ;;
    --dir) dir="$2"; shift 2 ;;
    --no-publish) publish=0; shift ;;
    *) echo "evolution_rigid.sh: unknown option $1 (allowed: --runs N, --population N, --generations N, --objectives SET, --held-out SEEDS, --kills LIST, --dir DIR, --no-publish)" >&2; exit 2 ;;
  esac
done
(cd "$root" && cargo build --release --quiet --bin hopswarm)
hs="${CARGO_TARGET_DIR:-$root/target}/release/hopswarm"
. "$root/launch_scripts/evolution_common.sh"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
held_n=$(python3 -c "import sys; a, _, b = sys.argv[1].partition('-'); print(int(b) - int(a) + 1 if b else len(a.split(',')))" "$held_out")
search=(--model rigid_body --scenario "$root/scenarios/castalia.toml" --objectives "$set")
mkdir -p "$dir"
how=(--out "$dir") started="ran"
if [ -f "$dir/checkpoint.json" ]; then how=(--resume "$dir") started="continued from its checkpoint and ran"; fi
echo "evolution_rigid.sh: $runs runs x $population x $generations generations, $set objectives, in $dir" >&2
t0=$(date +%s)
"$hs" evolve "${search[@]}" --runs "$runs" --population "$population" --generations "$generations" \
  --compare-seeds 2 "${how[@]}" > "$dir/evolve.log" || { cat "$dir/evolve.log" >&2; exit 1; }
t1=$(date +%s)
read -r d cov com <<< "$(constants "$dir/best.toml")"
n=$(landers_of "$dir/best.toml")
design "$tmp/paper65.toml" 65 5 1.0 0.05
design "$tmp/chosen65.toml" 65 "$d" "$cov" "$com"
echo "objectives,killed_percent,design,coverage,min_degree" > "$tmp/designs.csv"
table="| killed | eq (18): chosen | human (40, D 3) | paper's 65 / D 5 | chosen at N 65 | min degree: chosen / chosen at N 65 / 65, D 5 | connected seeds: same order | coverage: same order | cut short: human / chosen / chosen at N 65 / 65, D 5 |\n|---|---|---|---|---|---|---|---|---|\n"
for kf in $kills; do
  echo "evolution_rigid.sh: scoring on $held_out with $kf killed" >&2
  "$hs" score "$dir/best.toml" "$tmp/paper65.toml" "$tmp/chosen65.toml" "${search[@]}" --kill-fraction "$kf" \
    --seeds "$held_out" > "$tmp/score-$kf.md" 2> "$tmp/score-$kf.log" || { cat "$tmp/score-$kf.log" >&2; exit 1; }
  row="$(score_row "$tmp/score-$kf.md" "$kf" "$n" "$d" "$cov" "$com" "$set" "$tmp/designs.csv")"
  # the chosen design is the same at every kill fraction (it is in the note); the cut-short column
  # is the score table's last: rows human, chosen, paper's 65 / D 5, chosen at N 65
  table+="$(python3 - "$row" "$tmp/score-$kf.md" <<'PY'
import sys
row, path = sys.argv[1:]
cells = row.split(" | ")
rows = [l for l in open(path) if l.startswith("| ") and not l.startswith("| design") and not l.startswith("|---")]
cut = [[c.strip() for c in r.split("|")[1:-1]][-1] for r in rows]
print(" | ".join(cells[:1] + cells[2:]).rstrip(" |") + f" | {cut[0]} / {cut[1]} / {cut[3]} / {cut[2]} |")
PY
)\n"
done
t2=$(date +%s)
lines="$(grep -E '^(evolve:|cut short|best design)' "$dir/evolve.log" | sed 's/^/    /')"
printf "%b" "$table"
[ "$publish" = 1 ] || exit 0
"$hs" plot "$dir/pareto.csv" --kind pareto --size 1400x1000 --out "$root/docs/evolution_front_rigid.png" > /dev/null
"$hs" plot "$tmp/designs.csv" --kind designs --size 1400x600 --out "$root/docs/evolution_designs_rigid.png" > /dev/null
commit="$(git -C "$root" describe --always --dirty 2>/dev/null || echo unknown)"
evaluations=$(( runs * population * (generations + 1) ))
note="The search: $runs runs x population $population x $generations generations ($evaluations evaluations \
against the paper's 5 x 50 x 41 = 10250), \`--model rigid_body\` on \`scenarios/castalia.toml\` (40 landers, 12000 \
steps of 0.1 s), seed 1, 10 % killed at step 20, \`--objectives $set\`; this invocation $started $(( (t1 - t0) / 60 )) \
min on this machine's $(nproc) cores, and the scoring $(( (t2 - t1) / 60 )) min. The chosen design: N $n, D $d, \
C_cov $cov, C_com $com. Every design then scored on the held-out seeds $held_out ($held_n seeds) with the kill \
fraction of the row. Min degree is the survivors' mean minimum degree; connected, on how many of the held-out seeds \
the survivors stayed one graph; cut short, on how many the evaluation was cut as failed. Made $(date -u +%Y-%m-%d), \
commit $commit, by \`launch_scripts/evolution_rigid.sh${args:+ $args}\`. The search's own lines (of this invocation):"
python3 "$root/launch_scripts/put_section.py" "$root/docs/evolution.md" evolution_rigid.sh \
  "$(printf "## The rigid-body search on Castalia\n\n%s\n\n\`\`\`text\n%s\n\`\`\`\n\n%b\n%b" "$note" "$lines" "$table" \
  "![The final fronts of the rigid-body search](evolution_front_rigid.png)\n\n![Coverage and minimum degree of the survivors against the fraction killed, rigid body on Castalia, held-out seeds](evolution_designs_rigid.png)\n")"
echo "evolution_rigid.sh: table written to docs/evolution.md" >&2
