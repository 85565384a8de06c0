#!/usr/bin/env python3
"""Run pymoo 0.6's NSGA-II as the reference for hopswarm's, and score both with one indicator.

Usage:
  nsga2_pymoo.py --problem zdt1|zdt2|zdt3|dtlz2 [--population 100] [--generations 200]
                 [--seeds 1,2,3,4,5] [--ours FRONT.csv ...]

For each seed: pymoo's NSGA2(pop_size=POPULATION) with its defaults (SBX eta 15 prob 0.9,
polynomial mutation eta 20 with per-variable probability 1/n_var, duplicates eliminated) on
pymoo's own problem (get_problem("zdt1"), ...; dtlz2 with n_var 12 and n_obj 3), terminated
after GENERATIONS generations (the initial population is generation 1, so 200 generations of
100 are 20,000 evaluations). Each run is timed with time.perf_counter around minimize(), after
one untimed 2-generation warm-up run so that no run pays pymoo's lazy imports.

The score is the hypervolume of the final population's objective vectors (only its
non-dominated ones count) with pymoo.indicators.hv.HV(ref_point=[1.1] * n_obj), i.e. moocore's
exact hypervolume. The same indicator scores every front CSV given with --ours (header
`f1,f2` or `f1,f2,f3`, one row per point; globs are expanded and sorted), in the order given,
so both sides are scored by the same code, independent of hopswarm's.

`front_hv` is the same indicator on the true Pareto front, the supremum any population can
reach: pymoo's analytic front sampled at 10,000 points for ZDT (ZDT1 1.21 - 1/3, ZDT2
1.21 - 2/3), and 1.1^3 - pi/6 (the cube less the unit sphere's octant) for DTLZ2.

Prints one JSON object on stdout:
  {"problem", "pymoo_version", "n_var", "n_obj", "population", "generations", "evaluations",
   "seeds", "pymoo_hv", "pymoo_time_s", "pymoo_front_size", "ours_hv", "ours_front_size",
   "front_hv"}
"evaluations" is the count of the first seed's run (every seed's must agree).

Exit codes: 0 ok, 1 bad input (message on stderr), 2 pymoo missing (run tests/python/setup_venv.sh).
"""

import argparse
import glob
import json
import math
import sys
import time

try:
    import numpy as np
    import pymoo
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.indicators.hv import HV
    from pymoo.optimize import minimize
    from pymoo.problems import get_problem
    from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting
except ImportError as e:  # pragma: no cover - depends on the venv
    print(f"nsga2_pymoo.py: {e} (run tests/python/setup_venv.sh)", file=sys.stderr)
    sys.exit(2)

REFERENCE = 1.1
PROBLEMS = {
    "zdt1": {},
    "zdt2": {},
    "zdt3": {},
    "dtlz2": {"n_var": 12, "n_obj": 3},
}


class BadInput(Exception):
    pass


def make_problem(name):
    return get_problem(name, **PROBLEMS[name])


def true_front_hv(name, problem, hv):
    if name == "dtlz2":
        return REFERENCE**problem.n_obj - math.pi / 6.0
    # pymoo's analytic front, uncached, densely sampled (ZDT3's is its five pieces)
    return float(hv(problem._calc_pareto_front(10000)))


def non_dominated(F):
    return F[NonDominatedSorting().do(F, only_non_dominated_front=True)]


def run_pymoo(problem, population, generations, seed):
    algorithm = NSGA2(pop_size=population)
    start = time.perf_counter()
    res = minimize(problem, algorithm, ("n_gen", generations), seed=seed, verbose=False)
    elapsed = time.perf_counter() - start
    return res.pop.get("F"), res.algorithm.evaluator.n_eval, elapsed


def read_front(path, n_obj):
    want = ",".join(f"f{i + 1}" for i in range(n_obj))
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip()
        if header != want:
            raise BadInput(f"{path}: expected the header `{want}`, found `{header}`")
        rows = []
        for lineno, line in enumerate(f, start=2):
            line = line.strip()
            if not line:
                continue
            try:
                row = [float(x) for x in line.split(",")]
            except ValueError:
                row = []
            if len(row) != n_obj or not all(math.isfinite(x) for x in row):
                raise BadInput(f"{path}: line {lineno}: expected {n_obj} finite numbers, found `{line}`")
            rows.append(row)
    if not rows:
        raise BadInput(f"{path}: no points")
    return np.array(rows, dtype=float)


def expand(patterns):
    paths = []
    for p in patterns:
        for part in p.split(","):
            if not part:
                continue
            matches = sorted(glob.glob(part)) if glob.has_magic(part) else [part]
            if not matches:
                raise BadInput(f"--ours {part}: no file matches")
            paths.extend(matches)
    return paths


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--problem", required=True, choices=sorted(PROBLEMS))
    ap.add_argument("--population", type=int, default=100)
    ap.add_argument("--generations", type=int, default=200)
    ap.add_argument("--seeds", default="1,2,3,4,5")
    ap.add_argument("--ours", nargs="*", default=[], help="front CSVs (or globs, or comma-separated lists)")
    args = ap.parse_args()
    try:
        seeds = [int(s) for s in args.seeds.split(",") if s]
        if not seeds or args.population < 4 or args.generations < 1:
            raise BadInput("need at least one seed, --population >= 4 and --generations >= 1")
        problem = make_problem(args.problem)
        hv = HV(ref_point=np.full(problem.n_obj, REFERENCE))
        ours = [read_front(p, problem.n_obj) for p in expand(args.ours)]

        run_pymoo(problem, args.population, 2, seeds[0])  # warm-up, untimed
        pymoo_hv, pymoo_time, pymoo_size, evaluations = [], [], [], []
        for seed in seeds:
            F, n_eval, elapsed = run_pymoo(problem, args.population, args.generations, seed)
            pymoo_hv.append(float(hv(F)))
            pymoo_time.append(elapsed)
            pymoo_size.append(int(len(non_dominated(F))))
            evaluations.append(int(n_eval))
        if len(set(evaluations)) != 1:
            raise BadInput(f"pymoo's runs differ in evaluations: {evaluations}")

        out = {
            "problem": args.problem,
            "pymoo_version": pymoo.__version__,
            "n_var": int(problem.n_var),
            "n_obj": int(problem.n_obj),
            "population": args.population,
            "generations": args.generations,
            "evaluations": evaluations[0],
            "seeds": seeds,
            "pymoo_hv": pymoo_hv,
            "pymoo_time_s": pymoo_time,
            "pymoo_front_size": pymoo_size,
            "ours_hv": [float(hv(F)) for F in ours],
            "ours_front_size": [int(len(non_dominated(F))) for F in ours],
            "front_hv": true_front_hv(args.problem, problem, hv),
        }
    except (BadInput, OSError) as e:
        print(f"nsga2_pymoo.py: {e}", file=sys.stderr)
        return 1
    json.dump(out, sys.stdout)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
