#!/usr/bin/env python3
"""Evaluate ESA's polyhedral-gravity model on Castalia, as an independent check of core/asteroid.

Usage:
  check_gravity_esa.py IN.csv OUT.csv   points (header x_m,y_m,z_m) -> x_m,y_m,z_m,potential,ax,ay,az
  check_gravity_esa.py --bench N        ESA evaluations per second, one thread, N points 0-100 m
                                        above the surface (potential, acceleration and tensor)

Model: data/castalia/castalia.obj (km) scaled to metres, density 2100 kg/m^3,
polyhedral-gravity 3.3.1 with PolyhedronIntegrity.DISABLE (its orientation check misfires on
this mesh in metres, see data/castalia/README.md).

Sign convention of the output (the same as data/castalia/reference_points.csv and
hopswarm_asteroid): potential > 0, acceleration = +grad(potential), SI units. polyhedral-gravity
3.3.1 returns exactly this convention (its potential is positive and its acceleration points into
the body), which main() asserts at the origin before writing anything. Values are written with
repr(), i.e. the shortest text that round-trips the float64 exactly.

Exit codes: 0 ok, 1 bad input, 2 polyhedral_gravity missing (run tests/python/setup_venv.sh).
"""

import csv
import math
import os
import random
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OBJ = os.path.join(ROOT, "data", "castalia", "castalia.obj")
DENSITY = 2100.0
METRES_PER_KM = 1000.0

try:
    import polyhedral_gravity as pg
except ImportError:
    sys.stderr.write("check_gravity_esa.py: polyhedral_gravity is not installed; run tests/python/setup_venv.sh\n")
    sys.exit(2)


def load_castalia():
    if not os.path.exists(OBJ):
        sys.stderr.write(f"check_gravity_esa.py: {OBJ} missing (see data/castalia/README.md)\n")
        sys.exit(1)
    vertices, faces = [], []
    with open(OBJ) as f:
        for line in f:
            tok = line.split("#", 1)[0].split()
            if not tok:
                continue
            if tok[0] == "v":
                # The same float64 arithmetic as hopswarm_asteroid::parse_obj: value * 1000.0.
                vertices.append([float(x) * METRES_PER_KM for x in tok[1:4]])
            elif tok[0] == "f":
                faces.append([int(c.split("/")[0]) - 1 for c in tok[1:4]])
    return vertices, faces


def evaluable():
    vertices, faces = load_castalia()
    poly = pg.Polyhedron(
        polyhedral_source=(vertices, faces),
        density=DENSITY,
        normal_orientation=pg.NormalOrientation.OUTWARDS,
        integrity_check=pg.PolyhedronIntegrity.DISABLE,
    )
    return pg.GravityEvaluable(poly), vertices, faces


def check_sign_convention(ev):
    """Potential > 0 and acceleration into the body: at +x of the centre it must point to -x."""
    u, _, _ = ev([0.0, 0.0, 0.0], parallel=False)
    _, a, _ = ev([400.0, 0.0, 0.0], parallel=False)
    if not (u > 0 and a[0] < 0):
        sys.stderr.write(f"check_gravity_esa.py: unexpected ESA sign convention (U={u}, ax={a[0]})\n")
        sys.exit(1)


def convert(in_path, out_path):
    ev, _, _ = evaluable()
    check_sign_convention(ev)
    with open(in_path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    if not rows or [c.strip() for c in rows[0][:3]] != ["x_m", "y_m", "z_m"]:
        sys.stderr.write(f"check_gravity_esa.py: {in_path}: header must be x_m,y_m,z_m\n")
        sys.exit(1)
    points = [[float(c) for c in r[:3]] for r in rows[1:]]
    results = ev(points, parallel=False) if points else []
    if len(points) == 1:
        results = [results]
    with open(out_path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["x_m", "y_m", "z_m", "potential", "ax", "ay", "az"])
        for p, (u, a, _tensor) in zip(points, results):
            w.writerow([repr(v) for v in (p[0], p[1], p[2], u, a[0], a[1], a[2])])


def near_surface_points(vertices, faces, n, seed):
    """Uniform height 0-100 m along the outward normal above an area-weighted random face point."""
    rng = random.Random(seed)
    tris, areas = [], []
    for f in faces:
        a, b, c = (vertices[i] for i in f)
        u = [b[k] - a[k] for k in range(3)]
        v = [c[k] - a[k] for k in range(3)]
        cr = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
        nrm = math.sqrt(sum(x * x for x in cr))
        tris.append((a, u, v, [x / nrm for x in cr]))
        areas.append(0.5 * nrm)
    points = []
    for a, u, v, normal in rng.choices(tris, weights=areas, k=n):
        s, t = rng.random(), rng.random()
        if s + t > 1:
            s, t = 1 - s, 1 - t
        h = 100.0 * rng.random()
        points.append([a[k] + s * u[k] + t * v[k] + h * normal[k] for k in range(3)])
    return points


def bench(n):
    ev, vertices, faces = evaluable()
    points = near_surface_points(vertices, faces, n, 0x5EED)
    best = math.inf
    for _ in range(5):
        start = time.perf_counter()
        ev(points, parallel=False)
        best = min(best, time.perf_counter() - start)
    print(f"ESA polyhedral-gravity {pg.__version__} ({len(faces)} faces), one thread, {n} points 0-100 m above "
          f"the surface, best of 5: {n / best:.0f} evaluations/s ({1e6 * best / n:.1f} us each; "
          f"potential + acceleration + tensor)")


def main(argv):
    if len(argv) == 3 and argv[1] == "--bench":
        bench(int(argv[2]))
    elif len(argv) == 3:
        convert(argv[1], argv[2])
    else:
        sys.stderr.write(__doc__)
        sys.exit(1)


if __name__ == "__main__":
    main(sys.argv)
