#!/usr/bin/python3
"""Figures of a cortexfold study summary (docs/hdf5-schema.md, "study summary").

Run with Debian's /usr/bin/python3 (python3-h5py, python3-matplotlib, python3-numpy).

    /usr/bin/python3 scripts/plot_study.py out/summary.h5 [--outdir out/figures]

`cortexfold study` runs it after writing the summary, and `cortexfold plot OUT` runs it again on
an existing summary (docs/configuration.md, "Figures"); installed as
<prefix>/share/cortexfold/plot_study.py.

Writes, when the summary holds the data for them:
  corr_<texture>_<weighting>.png  correlation heatmaps over (a, b), one panel per step (Fig. 3)
  frob.png                        ||M(t) - M(0)||_F against t, one line per member
  folded_surfaces.png             last-step surfaces for a, b in {min, 1, max}, coloured by curvature (Fig. 4)
  eigenfunctions.png              six eigenfunctions on the smooth and the folded reference surface (Fig. 1)
Exits 1 with a message naming the file when the summary is missing, incomplete or malformed.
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
    sys.exit(f"plot_study.py: {e}; run with /usr/bin/python3 (Debian's python3-h5py, python3-matplotlib)")


def fail(msg):
    print(f"plot_study.py: error: {msg}", file=sys.stderr)
    sys.exit(1)


def save(fig, path):
    tmp = path + ".tmp"
    fig.savefig(tmp, dpi=110, bbox_inches="tight", format="png")
    plt.close(fig)
    os.replace(tmp, path)  # atomic: never a half-written PNG under the final name
    print(f"wrote {path}")


def heatmaps(f, outdir):
    a = f["grid/a"][()]
    b = f["grid/b"][()]
    steps = f["steps"][()]
    times = f["t"][()] if "t" in f else np.full(len(steps), np.nan)
    # Step 0 is left out: mapped back by M_ab^-1 every member equals the reference there.
    show = [k for k in range(len(steps)) if steps[k] != 0] or list(range(len(steps)))
    written = []
    for tex in sorted(f["corr"].keys()):
        for weighting in sorted(f["corr"][tex].keys()):
            C = f["corr"][tex][weighting][()]  # [n_steps, na, nb]
            vals = C[show][np.isfinite(C[show])]
            vmin = max(-1.0, np.floor((vals.min() if vals.size else 0.0) * 10) / 10)
            vmin = min(vmin, 0.9)
            n = len(show)
            fig, axes = plt.subplots(1, n, figsize=(3.9 * n + 1.2, 3.9), squeeze=False, constrained_layout=True)
            ext = [a[0] - 0.5 * da(a), a[-1] + 0.5 * da(a), b[0] - 0.5 * da(b), b[-1] + 0.5 * da(b)]
            for col, k in enumerate(show):
                ax = axes[0, col]
                im = ax.imshow(C[k].T, origin="lower", cmap="viridis", vmin=vmin, vmax=1.0, extent=ext, aspect="equal")
                ax.set_title(f"step {steps[k]}  (t = {times[k]:.4f})")
                ax.set_xlabel("a")
                if col == 0:
                    ax.set_ylabel("b")
                if len(a) * len(b) <= 49:
                    for i in range(len(a)):
                        for j in range(len(b)):
                            v = C[k, i, j]
                            ax.text(a[i], b[j], "n/a" if not np.isfinite(v) else f"{v:.3f}", ha="center",
                                    va="center", fontsize=8,
                                    color="w" if (np.isfinite(v) and v < vmin + 0.6 * (1 - vmin)) else "k")
            fig.colorbar(im, ax=axes[0, :].tolist(), shrink=0.9, label="Pearson r")
            fig.suptitle(f"Correlation of the {tex} texture with the reference (a = b = 1), {weighting}")
            path = os.path.join(outdir, f"corr_{tex}_{weighting}.png")
            save(fig, path)
            written.append(path)
    return written


def da(v):
    return float(v[1] - v[0]) if len(v) > 1 else 0.02


def frob_plot(f, outdir):
    if "frob" not in f:
        return []
    F = f["frob"][()]  # [n_steps, na, nb]
    t = f["t"][()]
    a = f["grid/a"][()]
    b = f["grid/b"][()]
    fig, ax = plt.subplots(figsize=(6, 4))
    for i in range(len(a)):
        for j in range(len(b)):
            ax.plot(t, F[:, i, j], marker="o", lw=1, alpha=0.7, label=f"a={a[i]:.2f}, b={b[j]:.2f}" if len(a) * len(b) <= 9 else None)
    ax.set_xlabel("t")
    ax.set_ylabel(r"$\|M(t) - M(0)\|_F$")
    ax.set_title("Global shape drift of each member (affine fit to the reference)")
    ax.grid(alpha=0.3)
    if len(a) * len(b) <= 9:
        ax.legend(fontsize=7)
    path = os.path.join(outdir, "frob.png")
    save(fig, path)
    return [path]


def draw_surface(ax, V, F, values, cmap="coolwarm", lim=None, view=(20, -60)):
    tri = V[F]
    fv = values[F].mean(axis=1)
    if lim is None:
        lim = np.nanpercentile(np.abs(fv), 98) or 1.0
    norm = matplotlib.colors.Normalize(vmin=-lim, vmax=lim)
    colors = matplotlib.cm.get_cmap(cmap)(norm(fv))
    # simple Lambert shading so folds read as folds
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True) + 1e-30
    light = np.array([0.3, -0.5, 0.8])
    light /= np.linalg.norm(light)
    shade = 0.55 + 0.45 * np.clip(n @ light, 0, 1)
    colors[:, :3] *= shade[:, None]
    pc = Poly3DCollection(tri, facecolors=colors, edgecolors="none", linewidths=0)
    ax.add_collection3d(pc)
    c = V.mean(axis=0)
    r = np.abs(V - c).max()
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(c[2] - r, c[2] + r)
    ax.view_init(*view)
    try:
        ax.set_box_aspect((1, 1, 1), zoom=1.5)
    except TypeError:  # matplotlib < 3.6
        ax.set_box_aspect((1, 1, 1))
    ax.set_axis_off()


def folded_surfaces(f, outdir):
    if "render/members" not in f:
        return []
    g = f["render/members"]
    names = sorted(g.keys(), key=lambda k: (g[k].attrs["b"], g[k].attrs["a"]))
    if not names:
        return []
    avals = sorted({float(g[k].attrs["a"]) for k in names})
    bvals = sorted({float(g[k].attrs["b"]) for k in names}, reverse=True)
    fig = plt.figure(figsize=(3.3 * len(avals), 3.1 * len(bvals)))
    lim = None
    for k in names:
        tex = g[k]["texture"][()]
        q = np.nanpercentile(np.abs(tex), 98)
        lim = q if lim is None else max(lim, q)
    for k in names:
        a, b = float(g[k].attrs["a"]), float(g[k].attrs["b"])
        idx = bvals.index(b) * len(avals) + avals.index(a) + 1
        ax = fig.add_subplot(len(bvals), len(avals), idx, projection="3d")
        draw_surface(ax, g[k]["positions"][()], g[k]["triangles"][()], g[k]["texture"][()], lim=lim)
        ax.set_title(f"a={a:.2f}, b={b:.2f}", fontsize=9)
    step = g.attrs.get("step", -1)
    tex = g.attrs.get("texture", "curvature")
    fig.suptitle(f"Surfaces at step {step} (mapped back by $M_{{ab}}^{{-1}}$), coloured by {tex}")
    path = os.path.join(outdir, "folded_surfaces.png")
    save(fig, path)
    return [path]


def eigenfunctions(f, outdir):
    if "render/eigen" not in f:
        return []
    g = f["render/eigen"]
    rows = [k for k in ("smooth", "folded") if k in g]
    if not rows:
        return []
    fig = plt.figure(figsize=(16, 3.0 * len(rows)))
    for r, k in enumerate(rows):
        V = g[k]["positions"][()]
        F = g[k]["triangles"][()]
        U = g[k]["eigenvectors"][()]  # [6, nV]: u1..u6
        chosen = set(int(x) for x in g[k]["selected"][()]) if "selected" in g[k] else set()
        step = g[k].attrs.get("step", -1)
        for j in range(min(6, U.shape[0])):
            ax = fig.add_subplot(len(rows), 6, r * 6 + j + 1, projection="3d")
            u = U[j]
            draw_surface(ax, V, F, u, lim=np.abs(u).max())
            mark = " [selected]" if (j + 1) in chosen else ""
            ax.set_title(f"{k} (step {step}): u{j + 1}{mark}", fontsize=8, color="darkred" if mark else "k")
    fig.suptitle("Six first non-trivial Laplace-Beltrami eigenfunctions (blue -, red +); selected ones marked")
    path = os.path.join(outdir, "eigenfunctions.png")
    save(fig, path)
    return [path]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("summary")
    ap.add_argument("--outdir", default=None, help="folder for the PNGs (default: <summary folder>/figures)")
    args = ap.parse_args()
    if not os.path.isfile(args.summary):
        fail(f"{args.summary}: no such file")
    outdir = args.outdir or os.path.join(os.path.dirname(os.path.abspath(args.summary)), "figures")
    os.makedirs(outdir, exist_ok=True)
    try:
        f = h5py.File(args.summary, "r")
    except OSError as e:
        fail(f"{args.summary}: not an HDF5 file ({e})")
    with f:
        if int(f.attrs.get("complete", 0)) != 1:
            fail(f"{args.summary}: incomplete (the study that wrote it was interrupted); rerun the study")
        if "grid/a" not in f and "grid/axes" in f:  # a grid over model keys: scripts/plot_axes.py
            import plot_axes  # beside this script (installed with it)

            written = plot_axes.plot_axes(f, outdir, save) + eigenfunctions(f, outdir)
            print(f"{len(written)} figures in {outdir}")
            return
        for need in ("grid/a", "grid/b", "steps", "corr"):
            if need not in f:
                fail(f"{args.summary}: missing /{need}; is this a cortexfold study summary?")
        written = heatmaps(f, outdir) + frob_plot(f, outdir) + folded_surfaces(f, outdir) + eigenfunctions(f, outdir)
    print(f"{len(written)} figures in {outdir}")


if __name__ == "__main__":
    main()
