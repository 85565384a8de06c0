#!/usr/bin/env python3
"""Regenerates castalia_40digit.csv: Werner & Scheeres (1997) gravity of Castalia evaluated with
40 significant digits (mpmath), to measure the float64 rounding of hopswarm_asteroid and of ESA's
polyhedral-gravity (whose values fill data/castalia/reference_points.csv).

Inputs are the float64 numbers the Rust code sees (OBJ km value * 1000.0 in float64, the CSV
points), converted exactly; G = 6.67430e-11 and density 2100 as float64. Only the arithmetic is
extended. Needs mpmath (pip install mpmath); takes about 6 s per point.

Run from this folder: python3 castalia_40digit.py > castalia_40digit.csv
"""

import os

import mpmath as mp

mp.mp.dps = 40
HERE = os.path.dirname(os.path.abspath(__file__))
OBJ = os.path.join(HERE, "..", "..", "..", "..", "data", "castalia", "castalia.obj")

POINTS = [
    # the seven rows of data/castalia/reference_points.csv
    ("origin", 0.0, 0.0, 0.0),
    ("interior +x 400 m", 400.0, 0.0, 0.0),
    ("+x vertex +1 m", 735.214, 0.0, 0.0),
    ("+z vertex +1 m", 0.0, 0.0, 290.373),
    ("face 333 centroid", 27.30001, 29.89214, 298.4021333333333),
    ("exterior 2 km +x", 2000.0, 0.0, 0.0),
    ("far 10 km +y", 0.0, 10000.0, 0.0),
    # extra points
    ("interior -x lobe", -500.0, 100.0, -50.0),
    ("1 mm off vertex 0", None, None, None),
    ("5 km diagonal", 2886.7513459481288, 2886.7513459481288, 2886.7513459481288),
    ("20 km -z", 0.0, 0.0, -20000.0),
]


def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def unit(a):
    n = mp.sqrt(dot(a, a))
    return [x / n for x in a]


def main():
    v64, faces = [], []
    for line in open(OBJ):
        tok = line.split("#", 1)[0].split()
        if tok and tok[0] == "v":
            v64.append([float(x) * 1000.0 for x in tok[1:4]])
        elif tok and tok[0] == "f":
            faces.append([int(x) - 1 for x in tok[1:4]])
    verts = [[mp.mpf(x) for x in v] for v in v64]
    normals = [unit(cross(sub(verts[f[1]], verts[f[0]]), sub(verts[f[2]], verts[f[0]]))) for f in faces]
    owner = {}
    for i, f in enumerate(faces):
        for k in range(3):
            owner[(f[k], f[(k + 1) % 3])] = i
    edges = []
    for (a, b), fa in owner.items():
        if a < b:
            fb = owner[(b, a)]
            t = unit(sub(verts[b], verts[a]))
            ea = unit(cross(t, normals[fa]))
            eb = unit(cross([-x for x in t], normals[fb]))
            dyad = [[normals[fa][i] * ea[j] + normals[fb][i] * eb[j] for j in range(3)] for i in range(3)]
            edges.append((a, b, dyad, mp.sqrt(dot(sub(verts[b], verts[a]), sub(verts[b], verts[a])))))
    g_rho = mp.mpf(6.67430e-11) * mp.mpf(2100.0)

    def evaluate(p):
        w = [sub(v, p) for v in verts]
        r = [mp.sqrt(dot(x, x)) for x in w]
        u, acc = mp.mpf(0), [mp.mpf(0)] * 3
        for i, f in enumerate(faces):
            wf, rf = [w[j] for j in f], [r[j] for j in f]
            num = dot(wf[0], cross(wf[1], wf[2]))
            den = rf[0] * rf[1] * rf[2] + rf[0] * dot(wf[1], wf[2]) + rf[1] * dot(wf[2], wf[0]) + rf[2] * dot(wf[0], wf[1])
            omega = 2 * mp.atan2(num, den) if num != 0 else mp.mpf(0)
            nd = dot(normals[i], wf[0])
            u -= nd * nd * omega
            acc = [acc[k] + normals[i][k] * nd * omega for k in range(3)]
        for a, b, dyad, e in edges:
            s = r[a] + r[b]
            big_l = mp.log((s + e) / (s - e))
            ew = [dot(dyad[k], w[a]) for k in range(3)]
            u += dot(w[a], ew) * big_l
            acc = [acc[k] - ew[k] * big_l for k in range(3)]
        return g_rho * u / 2, [g_rho * x for x in acc]

    print("# Castalia (castalia.obj km -> m), density 2100 kg/m^3, G = 6.67430e-11: Werner & Scheeres (1997) in")
    print("# 40-digit arithmetic (castalia_40digit.py, mpmath); potential > 0, acceleration = +grad(potential)")
    print("label,x_m,y_m,z_m,potential,ax,ay,az")
    for label, x, y, z in POINTS:
        if x is None:  # 1 mm outward from vertex 0 along the direction from the origin
            v = v64[0]
            n = sum(c * c for c in v) ** 0.5
            x, y, z = (c + 1e-3 * c / n for c in v)
        u, a = evaluate([mp.mpf(x), mp.mpf(y), mp.mpf(z)])
        vals = [repr(x), repr(y), repr(z)] + [mp.nstr(q, 25, min_fixed=1, max_fixed=0) for q in [u] + a]
        print(",".join([label] + vals), flush=True)


if __name__ == "__main__":
    main()
