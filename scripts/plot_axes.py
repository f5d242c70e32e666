#!/usr/bin/python3
"""Figures of a cortexfold study over any grid axes (docs/hdf5-schema.md §5.2, /grid/axes).

scripts/plot_study.py calls plot_axes() for a summary without /grid/a (a grid that is not the
seed paper's (a, b) study); run alone:

    /usr/bin/python3 scripts/plot_axes.py out/summary.h5 [--outdir out/figures]

Writes, per quantity Q (gi = the gyrification index; corr_<texture> = Pearson r of the member's
texture against the reference member's, plain weighting; wavelength = the fold wavelength, when
the study stored it: [analysis] wavelength = true; left out where GI < 1.02, no folds yet),
sweep_<Q>.png:
  one axis (or a zip of axes)   Q against the axis, one curve per snapshot step
  two axes (product)            heatmaps over the two axes, one panel per snapshot step
  three axes (product)          small multiples: rows = snapshot steps, columns = values of the
                                first axis, each panel a heatmap over the second and third axes
  more axes                     Q against the member index, one curve per snapshot step
Step 0 is left out when there are later ones. The reference member is marked (red).
"""
import argparse
import json
import os
import sys

import numpy as np

try:
    import h5py
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:  # pragma: no cover - environment problem
    sys.exit(f"plot_axes.py: {e}; run with /usr/bin/python3 (Debian's python3-h5py, python3-matplotlib)")


# GI from which a surface counts as folded in the wavelength figure (tests/cli/slow_fold_wavelength.sh
# uses the same threshold for "folds formed").
FOLDED_GI = 1.02


def default_save(fig, path):
    tmp = path + ".tmp"
    fig.savefig(tmp, dpi=110, bbox_inches="tight", format="png")
    plt.close(fig)
    os.replace(tmp, path)  # atomic: never a half-written PNG under the final name
    print(f"wrote {path}")


def read_axes(f):
    g = f["grid/axes"]
    keys = json.loads(g.attrs["keys"])
    combine = g.attrs["combine"]
    if isinstance(combine, bytes):
        combine = combine.decode()
    values = [g[str(i)][()] for i in range(len(keys))]
    members = json.loads(g.attrs["members"]) if "members" in g.attrs else []
    return keys, combine, values, members


def quantities(f):
    """(file stem, label, array [ns, ...]) for GI and every texture's plain correlation."""
    out = []
    if "gi" in f:
        out.append(("gi", "GI", f["gi"][()]))
    if "wavelength" in f:  # [analysis] wavelength = true
        # A surface that has not folded still has a dominant degree (the global shape or the
        # mesh limit): the figure leaves it out (n/a) where GI < FOLDED_GI; the summary keeps it.
        W = f["wavelength"][()].astype(float)
        if "gi" in f:
            W = np.where(f["gi"][()] >= FOLDED_GI, W, np.nan)
        out.append(("wavelength", f"fold wavelength (normalised length; n/a: GI < {FOLDED_GI})", W))
    if "corr" in f:
        for tex in sorted(f["corr"].keys()):
            if "plain" in f["corr"][tex]:
                out.append((f"corr_{tex}", f"r ({tex}) vs reference", f["corr"][tex]["plain"][()]))
    return out


def fmt(v):
    return f"{v:.4g}"


def curves(ax, x, Y, steps, times, show, xlabel, ylabel, ref_x=None, xticklabels=None):
    for k in show:
        ax.plot(x, Y[k], marker="o", lw=1.2, label=f"step {steps[k]} (t = {times[k]:.4f})")
    if ref_x is not None:
        ax.axvline(ref_x, color="r", lw=0.8, ls="--", label="reference")
    if xticklabels is not None:
        ax.set_xticks(x)
        ax.set_xticklabels(xticklabels, rotation=60, ha="right", fontsize=7)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)


def heatmap(ax, Z, xv, yv, xkey, ykey, vmin, vmax, ref=None, annotate=True):
    """Z [len(xv), len(yv)] drawn with xv along x; ticks at the values (any spacing)."""
    im = ax.imshow(Z.T, origin="lower", cmap="viridis", vmin=vmin, vmax=vmax, aspect="auto")
    ax.set_xticks(range(len(xv)))
    ax.set_xticklabels([fmt(v) for v in xv], fontsize=7)
    ax.set_yticks(range(len(yv)))
    ax.set_yticklabels([fmt(v) for v in yv], fontsize=7)
    ax.set_xlabel(xkey)
    ax.set_ylabel(ykey)
    if annotate and Z.size <= 64:
        for i in range(Z.shape[0]):
            for j in range(Z.shape[1]):
                v = Z[i, j]
                ax.text(i, j, "n/a" if not np.isfinite(v) else f"{v:.3f}", ha="center", va="center", fontsize=7,
                        color="w" if np.isfinite(v) and v < vmin + 0.6 * (vmax - vmin) else "k")
    if ref is not None:
        ax.add_patch(plt.Rectangle((ref[0] - 0.5, ref[1] - 0.5), 1, 1, fill=False, ec="r", lw=2))
    return im


def limits(Y):
    v = Y[np.isfinite(Y)]
    if not v.size:
        return 0.0, 1.0
    lo, hi = float(v.min()), float(v.max())
    return (lo, hi) if hi > lo else (lo - 0.5 * abs(lo) - 1e-3, hi + 0.5 * abs(hi) + 1e-3)


def plot_axes(f, outdir, save=default_save):
    """Writes the sweep figures of summary `f` (an open h5py.File) into outdir; returns their paths."""
    keys, combine, values, members = read_axes(f)
    steps = f["steps"][()]
    times = f["t"][()] if "t" in f else np.full(len(steps), np.nan)
    show = [k for k in range(len(steps)) if steps[k] != 0] or list(range(len(steps)))
    ref = int(f.attrs.get("reference_member", -1))
    shape = [len(v) for v in values] if combine == "product" else [len(values[0])]
    ref_pos = list(np.unravel_index(ref, shape)) if 0 <= ref < int(np.prod(shape)) else None
    written = []
    for stem, label, Y in quantities(f):
        path = os.path.join(outdir, f"sweep_{stem}.png")
        if combine == "zip" or len(keys) == 1:
            Y = Y.reshape(len(steps), -1)
            fig, ax = plt.subplots(figsize=(6.4, 4.2), constrained_layout=True)
            if len(keys) == 1:
                x = values[0]
                curves(ax, x, Y, steps, times, show, keys[0], label, ref_x=x[ref] if ref_pos else None)
            else:  # zip of several axes: the members in order, labelled by their values
                x = np.arange(Y.shape[1])
                names = members if len(members) == len(x) else [str(i) for i in x]
                curves(ax, x, Y, steps, times, show, " / ".join(keys), label, ref_x=ref if ref_pos else None,
                       xticklabels=names)
            ax.set_title(f"{label} over {', '.join(keys)}" + (" (zip)" if combine == "zip" and len(keys) > 1 else ""))
        elif len(keys) == 2:
            vmin, vmax = limits(Y[show])
            n = len(show)
            fig, axs = plt.subplots(1, n, figsize=(4.2 * n + 1.2, 3.9), squeeze=False, constrained_layout=True)
            for col, k in enumerate(show):
                im = heatmap(axs[0, col], Y[k], values[0], values[1], keys[0], keys[1], vmin, vmax, ref=ref_pos)
                axs[0, col].set_title(f"step {steps[k]}  (t = {times[k]:.4f})")
            fig.colorbar(im, ax=axs[0, :].tolist(), shrink=0.9, label=label)
            fig.suptitle(f"{label} over {keys[0]} x {keys[1]}")
        elif len(keys) == 3:
            vmin, vmax = limits(Y[show])
            rows, cols = len(show), len(values[0])
            fig, axs = plt.subplots(rows, cols, figsize=(3.6 * cols + 1.2, 3.2 * rows), squeeze=False,
                                    constrained_layout=True)
            for r, k in enumerate(show):
                for c in range(cols):
                    here = ref_pos[1:] if ref_pos and ref_pos[0] == c else None
                    im = heatmap(axs[r, c], Y[k, c], values[1], values[2], keys[1], keys[2], vmin, vmax, ref=here,
                                 annotate=Y[k, c].size <= 25)
                    axs[r, c].set_title(f"{keys[0]} = {fmt(values[0][c])}, step {steps[k]}", fontsize=8)
            fig.colorbar(im, ax=axs.ravel().tolist(), shrink=0.9, label=label)
            fig.suptitle(f"{label} over {keys[0]} x {keys[1]} x {keys[2]}")
        else:
            Y = Y.reshape(len(steps), -1)
            fig, ax = plt.subplots(figsize=(8, 4.2), constrained_layout=True)
            x = np.arange(Y.shape[1])
            names = members if len(members) == len(x) and len(x) <= 40 else None
            curves(ax, x, Y, steps, times, show, "member", label, ref_x=ref if ref_pos else None, xticklabels=names)
            ax.set_title(f"{label} over {len(keys)} axes ({', '.join(keys)})")
        save(fig, path)
        written.append(path)
    return written


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("summary")
    ap.add_argument("--outdir", default=None, help="folder for the PNGs (default: <summary folder>/figures)")
    args = ap.parse_args()
    outdir = args.outdir or os.path.join(os.path.dirname(os.path.abspath(args.summary)), "figures")
    os.makedirs(outdir, exist_ok=True)
    try:
        f = h5py.File(args.summary, "r")
    except OSError as e:
        sys.exit(f"plot_axes.py: error: {args.summary}: not an HDF5 file ({e})")
    with f:
        if "grid/axes" not in f:
            sys.exit(f"plot_axes.py: error: {args.summary}: no /grid/axes; is this a cortexfold study summary?")
        written = plot_axes(f, outdir)
    print(f"{len(written)} figures in {outdir}")


if __name__ == "__main__":
    main()
