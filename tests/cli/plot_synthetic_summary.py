#!/usr/bin/python3
"""A synthetic study summary in the layout of docs/hdf5-schema.md §5.2, for the figure tests
(tests/cli/plot_formats.sh, tests/install/run.sh): any grid size without simulating.

    /usr/bin/python3 tests/cli/plot_synthetic_summary.py OUT.h5 --na 11 --nb 11

Grid a, b = 0.9 .. 1.1 evenly; steps 0, 500, 9000, 22000 (dt 2.236e-5, the paper's times);
textures A1 and A2. The values are made up but shaped like a study's: r = 1 at step 0 and at the
reference, falling with the distance from it and with t (one NaN cell with status NODAL to
exercise "n/a"); ||M(t) - M(0)||_F growing with t and with |a - 1| + |b - 1|; rendered surfaces
(a sphere with folds) for a, b in {min, 1, max}; eigenfunctions (the degree-1 and degree-2
spherical harmonics) on the smooth and the folded sphere. Deterministic (no random numbers).
"""
import argparse
import json

import h5py
import numpy as np


def sphere(n_lat=28, n_lon=56):
    """A UV sphere: vertices [#V, 3] and outward triangles [#F, 3] (int32)."""
    verts = [(0.0, 0.0, 1.0)]
    for i in range(1, n_lat):
        th = np.pi * i / n_lat
        for j in range(n_lon):
            ph = 2 * np.pi * j / n_lon
            verts.append((np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph), np.cos(th)))
    verts.append((0.0, 0.0, -1.0))
    V = np.array(verts)
    ring = lambda i, j: 1 + (i - 1) * n_lon + (j % n_lon)  # noqa: E731
    F = []
    for j in range(n_lon):
        F.append((0, ring(1, j), ring(1, j + 1)))
    for i in range(1, n_lat - 1):
        for j in range(n_lon):
            p, q, r, s = ring(i, j), ring(i, j + 1), ring(i + 1, j), ring(i + 1, j + 1)
            F += [(p, r, s), (p, s, q)]
    last = len(V) - 1
    for j in range(n_lon):
        F.append((last, ring(n_lat - 1, j + 1), ring(n_lat - 1, j)))
    return V, np.array(F, dtype=np.int32)


def folded(V, amp):
    """The sphere with folds of relative depth amp, scaled to the brain's 1 : 0.8 : 0.65."""
    x, y, z = V.T
    bump = np.sin(7 * np.arctan2(y, x)) * np.sin(6 * np.arccos(np.clip(z, -1, 1)))
    W = V * (1 + amp * bump)[:, None]
    return W * np.array([1.0, 0.8, 0.65]), bump


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--na", type=int, default=11)
    ap.add_argument("--nb", type=int, default=11)
    args = ap.parse_args()
    na, nb = args.na, args.nb
    a = np.linspace(0.9, 1.1, na) if na > 1 else np.array([1.0])
    b = np.linspace(0.9, 1.1, nb) if nb > 1 else np.array([1.0])
    steps = np.array([0, 500, 9000, 22000], dtype=np.int64)
    dt = 2.236e-5
    t = steps * dt
    ns = len(steps)
    A, B = np.meshgrid(a, b, indexing="ij")
    dist = np.hypot(A - 1, B - 1) / 0.1414  # 1 at the grid's corners
    tf = t / t[-1]
    corr = {"A1": 1 - (0.02 + 0.5 * tf[:, None, None] ** 1.5) * dist[None] ** 1.3,
            "A2": 1 - (0.01 + 0.7 * tf[:, None, None] ** 1.2) * dist[None] ** 1.1}
    for C in corr.values():
        C[0] = 1.0
    frob = (np.abs(A - 1) + np.abs(B - 1))[None] * (0.3 + 0.7 * tf[:, None, None]) * 0.4
    frob[0] = 0.0
    status = np.zeros((ns, na, nb), dtype=np.int32)
    if na * nb > 1:  # one failed comparison: NaN r, status NODAL
        i, j = (na - 1, 0)
        status[-1, i, j] = 1
    with h5py.File(args.out, "w") as f:
        f.attrs["format"] = "cortexfold"
        f.attrs["command_line"] = "cortexfold study synthetic.toml"
        f.attrs["omp_threads"] = np.int64(2)
        f.attrs["version"] = "synthetic"
        f.create_dataset("config/toml", data="[study]\nname = \"synthetic\"\n")
        f.create_dataset("config/json", data="{}")
        f.attrs["study"] = "synthetic"
        f["grid/a"] = a
        f["grid/b"] = b
        f["steps"] = steps
        f["t"] = t
        f.attrs["dt"] = dt
        ref = int(np.argmin(np.abs(a - 1))) * nb + int(np.argmin(np.abs(b - 1)))
        f.attrs["reference_member"] = np.int64(ref)
        f["frob"] = frob
        f["frob_A"] = frob * 0.9
        f["norm_b"] = frob * 0.01
        f["gi"] = 1.0 + 0.5 * tf[:, None, None] * (1 + 0.1 * (A - 1))[None]
        for tex, C in corr.items():
            C = C.copy()
            C[status != 0] = np.nan
            f[f"corr/{tex}/plain"] = C
            f[f"corr/{tex}/area"] = np.where(np.isnan(C), np.nan, 1 - (1 - C) * 1.1)
            f[f"corr_reverse/{tex}/plain"] = C
            f[f"corr_reverse/{tex}/area"] = C
            f[f"map/{tex}/flipped_area_fraction"] = np.zeros((ns, na, nb))
            f[f"map/{tex}/degree"] = np.ones((ns, na, nb))
            f[f"status/{tex}"] = status
            f[f"status/{tex}"].attrs["codes"] = "0=OK 1=NODAL 2=EIGEN 3=GATE 4=CONSTANT 5=OTHER"
            f[f"selection/{tex}"] = np.tile(np.array([1, 2, 3], dtype=np.int32), (ns, na, nb, 1))
        f.create_dataset("members_json", data="{}")
        V, F = sphere()
        rm = f.create_group("render/members")
        rm.attrs["step"] = np.int64(steps[-1])
        for av in sorted({a[0], 1.0, a[-1]}):
            for bv in sorted({b[0], 1.0, b[-1]}):
                P, bump = folded(V, 0.06 + 0.2 * abs(av - 1) + 0.1 * abs(bv - 1))
                g = rm.create_group(f"a{av:.4f}_b{bv:.4f}")
                g["positions"] = P
                g["texture"] = 8.0 * bump  # a curvature-like field (1/length)
                g["triangles"] = F
                g.attrs["a"] = float(av)
                g.attrs["b"] = float(bv)
                rm.attrs["texture"] = "A2"
        x, y, z = V.T
        harmonics = np.array([x, y, z, x * y, y * z, 3 * z * z - 1]) / np.sqrt(4 * np.pi / 3)
        for name, amp, step in (("smooth", 0.0, steps[1]), ("folded", 0.12, steps[-1])):
            g = f.create_group(f"render/eigen/{name}")
            g["eigenvectors"] = harmonics
            g["positions"] = folded(V, amp)[0]
            g["triangles"] = F
            g["selected"] = np.array([1, 2, 3], dtype=np.int32)
            g.attrs["step"] = np.int64(step)
        f.attrs["member_run_hashes"] = json.dumps({})
        f.attrs["member_analysis_hashes"] = json.dumps({})
        f.attrs["complete"] = np.int64(1)


if __name__ == "__main__":
    main()
