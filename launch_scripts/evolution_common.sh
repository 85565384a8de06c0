# Helpers of the evolution scripts (evolution_answer.sh, evolution_rigid.sh), sourced with
# $root set to the workspace.

# a scenario file with the design `landers degree c_cov c_com` on coverage.toml (`hopswarm score`
# takes only the design from it, whatever the base)
design() {
  python3 - "$root/scenarios/coverage.toml" "$1" "$2" "$3" "$4" "$5" <<'PY'
import re, sys
src, out, n, d, cov, com = sys.argv[1:]
text = open(src).read()
def put(text, table, key, value):
    # replace `key = ...` inside [table], or add it at the table's start
    pat = re.compile(r"(^\[" + re.escape(table) + r"\]\n)((?:(?!^\[).*\n)*)", re.M)
    m = pat.search(text)
    if not m:
        return text + f"\n[{table}]\n{key} = {value}\n"
    body = m.group(2)
    line = re.compile(r"^" + re.escape(key) + r"\s*=.*$", re.M)
    body = line.sub(f"{key} = {value}", body) if line.search(body) else f"{key} = {value}\n" + body
    return text[:m.start(2)] + body + text[m.end(2):]
text = re.sub(r"^landers\s*=.*$", f"landers = {n}", text, count=1, flags=re.M)
for key, value in [("degree", d), ("c_cov", cov), ("c_obs", cov), ("c_com", com)]:
    text = put(text, "planner", key, value)
open(out, "w").write(text)
PY
}

# the planner constants of a best.toml: "degree c_cov c_com"
constants() {
  python3 -c "
import tomllib, sys
p = tomllib.load(open(sys.argv[1], 'rb'))['planner']
print(p['degree'], p['c_cov'], p['c_com'])" "$1"
}

# One table row from a `hopswarm score` table of (human, chosen, paper's 65 / D 5, chosen at N 65):
# score_row SCORE_MD KILL_FRACTION N D C_COV C_COM OBJECTIVES DESIGNS_CSV (the designs' coverage
# and minimum degree are appended to DESIGNS_CSV for `hopswarm plot --kind designs`)
score_row() {
  python3 - "$@" <<'PY'
import sys
path, kf, n, d, cov, com, objectives, csv = sys.argv[1:]
rows = [l for l in open(path) if l.startswith("| ") and not l.startswith("| design") and not l.startswith("|---")]
cells = [[c.strip().strip("*") for c in r.split("|")[1:-1]] for r in rows]
human, chosen, paper, chosen65 = cells[0], cells[1], cells[2], cells[3]
with open(csv, "a") as f:
    for name, r in [("human 40 / D 3", human), ("paper's 65 / D 5", paper), ("chosen", chosen), ("chosen at N 65", chosen65)]:
        f.write(f"{objectives},{float(kf) * 100:g},{name},{r[10]},{r[15]}\n")
eq = lambda r: r[9]
print(f"| {float(kf) * 100:.0f} % | {n}, {d}, {cov}, {com} | **{eq(chosen)}** | {eq(human)} | {eq(paper)} | {eq(chosen65)} | "
      f"{chosen[15]} / {chosen65[15]} / {paper[15]} | {chosen[16]} / {chosen65[16]} / {paper[16]} | "
      f"{chosen[10]} / {chosen65[10]} / {paper[10]} |")
PY
}

# the number of landers of a scenario file (a search's best.toml)
landers_of() {
  python3 -c "import tomllib, sys; print(tomllib.load(open(sys.argv[1], 'rb'))['landers'])" "$1"
}
