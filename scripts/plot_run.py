#!/usr/bin/python3
"""Figures of one cortexfold simulation result: GI(t) and the surface at chosen times.

Run with Debian's /usr/bin/python3 (python3-h5py, python3-matplotlib, python3-numpy).

    /usr/bin/python3 scripts/plot_run.py RUN.h5 [--t 0,0.0112,0.2012,0.4919,1] [--outdir DIR]
                                        [--texture A2] [--label TEXT] [--format png] [--dpi 150]

Writes into DIR (default: next to RUN.h5):
  <stem>_gi.<fmt>        gyrification index (surface area / convex-hull area) of every snapshot against
                         model time t (the snapshots' `gi` attribute, docs/hdf5-schema.md section 2.4)
  <stem>_surfaces.<fmt>  the outer surface at the snapshots nearest to each --t, two views each
                         (lateral: seen from +x, elevation 0, azimuth 0; dorsal: from +z, elevation
                         90), coloured by the texture of `cortexfold analyze --texture T` when the
                         result has it (/analysis/<step>/textures/<T>), else by the cotangent mean
                         curvature computed here (1/length in the input's units, > 0 on convex parts)
Positions are shown in the input's units and frame (x = c + s R x', section 2.3). A perturbed run
is drawn as simulated (its anatomy M_ab x'), not mapped back.
Exits 1 with a message naming the file when it is missing or not a complete result.
"""
import argparse
import os
import sys

import numpy as np

try:
    import h5py
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
except ImportError as e:  # pragma: no cover - environment problem
    sys.exit(f"plot_run.py: {e}; run with /usr/bin/python3 (Debian's python3-h5py, python3-matplotlib)")


def fail(msg):
    print(f"plot_run.py: error: {msg}", file=sys.stderr)
    sys.exit(1)


def save(fig, path, fmt, dpi):
    tmp = path + ".tmp"
    fig.savefig(tmp, dpi=dpi, bbox_inches="tight", format=fmt)
    plt.close(fig)
    os.replace(tmp, path)  # atomic: never a half-written figure under the final name
    print(f"wrote {path}")


def mean_curvature(V, F):
    """Cotangent mean curvature H = |L x| / 2 per vertex (barycentric area), signed > 0 where convex."""
    n = len(V)
    L = np.zeros((n, 3))
    area = np.zeros(n)
    nrm = np.zeros((n, 3))
    for k in range(3):
        i, j, l = F[:, k], F[:, (k + 1) % 3], F[:, (k + 2) % 3]
        u = V[j] - V[i]
        w = V[l] - V[i]
        cot = np.einsum("ij,ij->i", u, w) / np.maximum(np.linalg.norm(np.cross(u, w), axis=1), 1e-300)
        # the angle at i weights the opposite edge (j, l)
        d = V[l] - V[j]
        np.add.at(L, j, cot[:, None] * d)
        np.add.at(L, l, -cot[:, None] * d)
    fn = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    fa = 0.5 * np.linalg.norm(fn, axis=1)
    for k in range(3):
        np.add.at(area, F[:, k], fa / 3.0)
        np.add.at(nrm, F[:, k], fn)
    Hn = L / (4.0 * np.maximum(area, 1e-300))[:, None]  # = mean-curvature normal / 2 ... (H n)
    sign = -np.sign(np.einsum("ij,ij->i", Hn, nrm))
    return sign * np.linalg.norm(Hn, axis=1)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("result")
    p.add_argument("--t", default="", help="comma-separated model times (default: every snapshot, at most 6)")
    p.add_argument("--outdir", default="")
    p.add_argument("--texture", default="A2")
    p.add_argument("--label", default="")
    p.add_argument("--format", default="png", choices=["png", "pdf", "svg"])
    p.add_argument("--dpi", type=int, default=150)
    args = p.parse_args()
    if not os.path.isfile(args.result):
        fail(f"{args.result}: no such file")
    outdir = args.outdir or os.path.dirname(os.path.abspath(args.result))
    os.makedirs(outdir, exist_ok=True)
    stem = os.path.splitext(os.path.basename(args.result))[0]
    try:
        f = h5py.File(args.result, "r")
    except OSError as e:
        fail(f"{args.result}: not an HDF5 file ({e})")
    with f:
        if int(f.attrs.get("complete", 0)) != 1 or "snapshots" not in f:
            fail(f"{args.result}: not a complete simulation result (attribute complete != 1 or no /snapshots)")
        c = f["mesh/normalization/center"][()]
        s = float(f["mesh/normalization"].attrs["scale"])
        R = f["mesh/normalization/rotation"][()] if "rotation" in f["mesh/normalization"] else np.eye(3)
        units = f["mesh/normalization"].attrs.get("input_units", b"unknown")
        units = units.decode() if isinstance(units, bytes) else str(units)
        tri = f["mesh/surface/triangles_local"][()]
        snaps = sorted(f["snapshots"].keys(), key=int)
        t = np.array([f["snapshots"][k].attrs["t"] for k in snaps])
        gi = np.array([f["snapshots"][k].attrs["gi"] for k in snaps])
        label = args.label or stem

        fig, ax = plt.subplots(figsize=(5, 3.4))
        ax.plot(t, gi, "o-", color="tab:blue")
        ax.set_xlabel("model time t")
        ax.set_ylabel("GI = area / hull area")
        ax.set_title(f"{label}: gyrification index", fontsize=10)
        ax.grid(alpha=0.3)
        save(fig, os.path.join(outdir, f"{stem}_gi.{args.format}"), args.format, args.dpi)

        if args.t:
            want = [float(x) for x in args.t.split(",")]
            pick = [snaps[int(np.argmin(np.abs(t - w)))] for w in want]
        else:
            pick = snaps if len(snaps) <= 6 else [snaps[int(round(i))] for i in np.linspace(0, len(snaps) - 1, 6)]
        fields, pos = [], []
        for k in pick:
            X = c + s * f["snapshots"][k]["surface_positions"][()] @ R.T
            g = f.get(f"analysis/{k}/textures/{args.texture}")
            if g is not None:
                val = g[()]
                if args.texture in ("A2", "A1_curv"):
                    val = val / s  # 1/normalised length -> 1/input length
                name = f"{args.texture} (analyze)"
            else:
                val = mean_curvature(X, tri)
                name = "mean curvature"
            fields.append(val)
            pos.append(X)
        allv = np.concatenate(fields)
        lim = float(np.percentile(np.abs(allv), 98)) or 1.0
        unit = f"1/{units}" if units not in ("unknown", "") and args.texture != "A1" else ("rad" if args.texture == "A1" else "1/length")
        views = [("lateral (from +x)", 0, 0), ("dorsal (from +z)", 90, -90)]
        fig = plt.figure(figsize=(2.6 * len(pick) + 1.0, 5.0))
        for col, (k, X, val) in enumerate(zip(pick, pos, fields)):
            tk = float(f["snapshots"][k].attrs["t"])
            gk = float(f["snapshots"][k].attrs["gi"])
            for row, (vname, elev, azim) in enumerate(views):
                ax = fig.add_subplot(2, len(pick), row * len(pick) + col + 1, projection="3d")
                face = val[tri].mean(axis=1)
                cm = plt.get_cmap("coolwarm")
                cols = cm(np.clip(0.5 + 0.5 * face / lim, 0, 1))
                # Lambert shading with the light at the eye, so that folds read as relief
                fnrm = np.cross(X[tri[:, 1]] - X[tri[:, 0]], X[tri[:, 2]] - X[tri[:, 0]])
                fnrm /= np.maximum(np.linalg.norm(fnrm, axis=1), 1e-300)[:, None]
                el, az = np.radians(elev), np.radians(azim)
                eye = np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
                shade = 0.35 + 0.65 * np.clip(fnrm @ eye, 0, 1)
                cols[:, :3] *= shade[:, None]
                pc = Poly3DCollection(X[tri], facecolors=cols, edgecolors=cols, linewidths=0.2)
                ax.add_collection3d(pc)
                # one box for every panel, so that growth shows as size
                mn = np.min([P.min(axis=0) for P in pos], axis=0)
                mx = np.max([P.max(axis=0) for P in pos], axis=0)
                ctr, half = (mn + mx) / 2, (mx - mn).max() / 2
                ax.set_xlim(ctr[0] - half, ctr[0] + half)
                ax.set_ylim(ctr[1] - half, ctr[1] + half)
                ax.set_zlim(ctr[2] - half, ctr[2] + half)
                ax.view_init(elev=elev, azim=azim)
                ax.set_axis_off()
                if row == 0:
                    ax.set_title(f"step {int(k)}, t = {tk:.4f}\nGI {gk:.3f}", fontsize=8)
                if col == 0:
                    ax.text2D(-0.05, 0.5, vname, transform=ax.transAxes, rotation=90, va="center", fontsize=8)
        sm = plt.cm.ScalarMappable(cmap="coolwarm", norm=plt.Normalize(-lim, lim))
        cb = fig.colorbar(sm, ax=fig.axes, shrink=0.6, pad=0.02)
        cb.set_label(f"{name} [{unit}]")
        fig.suptitle(label, fontsize=10)
        save(fig, os.path.join(outdir, f"{stem}_surfaces.{args.format}"), args.format, args.dpi)


if __name__ == "__main__":
    main()
