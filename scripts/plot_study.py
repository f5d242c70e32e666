#!/usr/bin/python3
"""Figures of a cortexfold study summary (docs/hdf5-schema.md, "study summary").

Run with Debian's /usr/bin/python3 (python3-h5py, python3-matplotlib, python3-numpy).

    /usr/bin/python3 scripts/plot_study.py out/summary.h5 [--outdir out/figures]
                     [--format png,pdf,svg] [--dpi 150]

`cortexfold study` runs it after writing the summary, and `cortexfold plot OUT` runs it again on
an existing summary (docs/configuration.md, "Figures"); installed with its sibling plot_*.py
modules as <prefix>/share/cortexfold/plot_study.py.

Writes, when the summary holds the data for them, each once per requested format (pdf and svg
are vector files; the shaded surfaces inside them are rasterised at --dpi):
  corr_<texture>_<weighting>  Pearson r with the reference over the (a, b) grid, one panel per
                              step after 0 (Fig. 3); ticks at the grid values, r in every cell
  frob                        ||M(t) - M(0)||_F against t: one line per member up to 10
                              members, else the median with 25-75 % and 5-95 % bands
  frob_grid                   ||M(t) - M(0)||_F over the (a, b) grid, one panel per step after 0
  folded_surfaces             last-step surfaces for a, b in {min, 1, max}, coloured by the
                              rendered texture, one colour bar with its unit (Fig. 4)
  eigenfunctions              six eigenfunctions on the smooth and the folded reference surface,
                              a colour bar per panel (Fig. 1)
Colour maps, the same in every figure: r in RdBu_r on Fisher's z = atanh(r), centred at r = 0
(red: agrees with the reference; the z scale spreads the values near 1 that the study
produces); signed surface fields (curvature, angles, eigenfunctions) in RdBu_r centred at 0;
non-negative magnitudes (the Frobenius norms) in viridis. The 3-D view of every surface panel
is stated in its figure's title (matplotlib azimuth / elevation, degrees).
Exits 1 with a message naming the file when the summary is missing, incomplete or malformed,
2 for a bad command line.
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

FORMATS = ("png", "pdf", "svg")
SIGNED_CMAP = "RdBu_r"  # r, curvature, eigenfunctions: blue negative, red positive
MAGNITUDE_CMAP = "viridis"  # non-negative quantities
VIEW = (20, -60)  # (elevation, azimuth) in degrees, matplotlib's convention
# Units of the textures (docs/configuration.md, "Named choices"); lengths are normalised (the
# brain's largest half-extent is 1).
TEXTURE_UNITS = {"A1": "rad", "A2": "1/length", "A1curv": "1/length"}
TEXTURE_NAMES = {"A1": "normal-edge angle A1", "A2": "mean curvature A2", "A1curv": "A1 curvature"}
BAND_ABOVE = 10  # members: more than this and frob draws a median with percentile bands
# Vector files keep their text as text (editable in a paper's layout, searchable): SVG <text>
# elements, PDF TrueType fonts instead of Type 3.
matplotlib.rcParams["svg.fonttype"] = "none"
matplotlib.rcParams["pdf.fonttype"] = 42


def fail(msg):
    print(f"plot_study.py: error: {msg}", file=sys.stderr)
    sys.exit(1)


def view_text():
    return f"view: azimuth {VIEW[1]}\N{DEGREE SIGN}, elevation {VIEW[0]}\N{DEGREE SIGN}"


class Saver:
    """Writes each figure once per format, atomically (temp file + rename)."""

    def __init__(self, outdir, formats, dpi):
        self.outdir, self.formats, self.dpi = outdir, formats, dpi
        self.written = []

    def __call__(self, fig, stem):
        for fmt in self.formats:
            path = os.path.join(self.outdir, f"{stem}.{fmt}")
            tmp = path + ".tmp"
            fig.savefig(tmp, dpi=self.dpi, bbox_inches="tight", format=fmt, metadata=metadata(fmt))
            os.replace(tmp, path)  # never a half-written figure under the final name
            print(f"wrote {path}")
            self.written.append(path)
        plt.close(fig)


def metadata(fmt):
    # No creation date: the same summary gives the same PDF/SVG bytes.
    if fmt == "pdf":
        return {"Creator": "cortexfold plot_study.py", "CreationDate": None}
    if fmt == "svg":
        return {"Creator": "cortexfold plot_study.py", "Date": None}
    return {"Software": "cortexfold plot_study.py"}


def half_step(v):
    return 0.5 * float(v[1] - v[0]) if len(v) > 1 else 0.01


def grid_panel(fig, ax, values, a, b, cmap, norm, fmt_cell):
    """One (a, b) heatmap: cells centred on the grid values, ticks at the grid values, the value
    written in every cell at a size that fits the cell."""
    ext = [a[0] - half_step(a), a[-1] + half_step(a), b[0] - half_step(b), b[-1] + half_step(b)]
    im = ax.imshow(values.T, origin="lower", cmap=cmap, norm=norm, extent=ext, aspect="auto",
                   interpolation="nearest")
    rotate = len(a) > 14
    ax.set_xticks(a, [f"{v:g}" for v in a], rotation=90 if rotate else 0)
    ax.set_yticks(b, [f"{v:g}" for v in b])
    ax.tick_params(labelsize=8)
    ax.set_xlabel("a")
    # Cell labels: about a third of the cell width per character of "0.000".
    fig.canvas.draw_idle()
    bbox = ax.get_window_extent().transformed(fig.dpi_scale_trans.inverted())
    cell_pt = 72.0 * min(bbox.width / len(a), bbox.height / len(b))
    size = float(np.clip(cell_pt / 3.4, 4.5, 9.0))
    cm = plt.get_cmap(cmap)
    for i in range(len(a)):
        for j in range(len(b)):
            v = values[i, j]
            if np.isfinite(v):
                r, g, bl, _ = cm(norm(v))
                dark = 0.299 * r + 0.587 * g + 0.114 * bl < 0.5
                ax.text(a[i], b[j], fmt_cell(v), ha="center", va="center", fontsize=size, color="w" if dark else "k")
            else:
                ax.text(a[i], b[j], "n/a", ha="center", va="center", fontsize=size, color="0.3")
    return im


def panel_size(na, nb):
    w = max(3.6, 0.46 * na + 1.0)
    return w, w * max(nb, 1) / max(na, 1) + 0.4


def shown_steps(steps):
    # Step 0 is left out: mapped back by M_ab^-1 every member equals the reference there.
    return [k for k in range(len(steps)) if steps[k] != 0] or list(range(len(steps)))


def fisher_norm():
    lim = 0.9999
    z = lambda r: np.arctanh(np.clip(r, -lim, lim))  # noqa: E731
    return matplotlib.colors.FuncNorm((z, np.tanh), vmin=-lim, vmax=lim)


def step_title(steps, times, k):
    return f"step {steps[k]}  (t = {times[k]:.4g})"


def grid_figure(f, save, values, stem, cmap, norm, cbar_label, title, fmt_cell, cbar_ticks=None):
    a = f["grid/a"][()]
    b = f["grid/b"][()]
    steps = f["steps"][()]
    times = f["t"][()] if "t" in f else np.full(len(steps), np.nan)
    show = shown_steps(steps)
    w, h = panel_size(len(a), len(b))
    fig, axes = plt.subplots(1, len(show), figsize=(w * len(show) + 1.3, h), squeeze=False, constrained_layout=True)
    im = None
    for col, k in enumerate(show):
        ax = axes[0, col]
        im = grid_panel(fig, ax, values[k], a, b, cmap, norm, fmt_cell)
        ax.set_title(step_title(steps, times, k), fontsize=10)
        if col == 0:
            ax.set_ylabel("b")
    cb = fig.colorbar(im, ax=axes[0, :].tolist(), shrink=0.9, label=cbar_label)
    if cbar_ticks is not None:
        cb.set_ticks(cbar_ticks)
        cb.set_ticklabels([f"{t:g}" for t in cbar_ticks])
    fig.suptitle(title)
    save(fig, stem)


def heatmaps(f, save):
    for tex in sorted(f["corr"].keys()):
        for weighting in sorted(f["corr"][tex].keys()):
            C = f["corr"][tex][weighting][()]  # [n_steps, na, nb]
            ticks = [-0.99, -0.9, -0.5, 0, 0.5, 0.9, 0.99, 0.999]
            grid_figure(f, save, C, f"corr_{tex}_{weighting}", SIGNED_CMAP, fisher_norm(),
                        "Pearson r with the reference (colour: atanh r)",
                        f"Correlation of the {tex} texture with the reference member (a = b = 1), {weighting}",
                        lambda v: f"{v:.3f}", cbar_ticks=ticks)


def frob_grid(f, save):
    if "frob" not in f:
        return
    F = f["frob"][()]
    vals = F[np.isfinite(F)]
    vmax = float(vals.max()) if vals.size and vals.max() > 0 else 1.0
    norm = matplotlib.colors.Normalize(vmin=0.0, vmax=vmax)
    grid_figure(f, save, F, "frob_grid", MAGNITUDE_CMAP, norm, r"$\|M(t) - M(0)\|_F$ (dimensionless)",
                "Global shape drift over the grid (affine fit of each member to the reference)",
                lambda v: f"{v:.3f}")


def frob_plot(f, save):
    if "frob" not in f:
        return
    F = f["frob"][()]  # [n_steps, na, nb]
    t = f["t"][()]
    a = f["grid/a"][()]
    b = f["grid/b"][()]
    n = len(a) * len(b)
    fig, ax = plt.subplots(figsize=(6.4, 4.2), constrained_layout=True)
    if n <= BAND_ABOVE:
        cm = plt.get_cmap("tab10")
        for i in range(len(a)):
            for j in range(len(b)):
                ax.plot(t, F[:, i, j], marker="o", lw=1.2, color=cm((i * len(b) + j) % 10),
                        label=f"a = {a[i]:g}, b = {b[j]:g}")
        ax.legend(fontsize=7, ncol=2 if n > 5 else 1)
        ax.set_title(f"Global shape drift of each of the {n} members")
    else:
        M = F.reshape(len(t), n)
        with np.errstate(all="ignore"):
            q = {p: np.nanpercentile(M, p, axis=1) for p in (0, 5, 25, 50, 75, 95, 100)}
        c = plt.get_cmap(MAGNITUDE_CMAP)(0.35)
        ax.fill_between(t, q[5], q[95], color=c, alpha=0.2, lw=0, label="5-95 %")
        ax.fill_between(t, q[25], q[75], color=c, alpha=0.45, lw=0, label="25-75 %")
        ax.plot(t, q[50], color=c, lw=2, marker="o", label="median")
        ax.plot(t, q[100], color="0.35", lw=0.8, ls=":", label="max")
        ax.plot(t, q[0], color="0.35", lw=0.8, ls="--", label="min")
        ax.legend(fontsize=8)
        ax.set_title(f"Global shape drift over the {n} members")
    ax.set_xlabel("model time t")
    ax.set_ylabel(r"$\|M(t) - M(0)\|_F$ (dimensionless)")
    ax.grid(alpha=0.3)
    save(fig, "frob")


def draw_surface(ax, V, F, values, norm, cmap=SIGNED_CMAP):
    tri = V[F]
    fv = values[F].mean(axis=1)
    colors = plt.get_cmap(cmap)(norm(fv))
    # Lambert shading so folds read as folds; the colour bar gives the unshaded colours.
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True) + 1e-30
    light = np.array([0.3, -0.5, 0.8])
    light /= np.linalg.norm(light)
    shade = 0.55 + 0.45 * np.clip(n @ light, 0, 1)
    colors[:, :3] *= shade[:, None]
    pc = Poly3DCollection(tri, facecolors=colors, edgecolors="none", linewidths=0)
    pc.set_rasterized(True)  # vector output keeps the surface as one image, not 10^5 polygons
    ax.add_collection3d(pc)
    c = V.mean(axis=0)
    r = np.abs(V - c).max()
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(c[2] - r, c[2] + r)
    ax.view_init(*VIEW)
    try:
        ax.set_box_aspect((1, 1, 1), zoom=1.5)
    except TypeError:  # matplotlib < 3.6
        ax.set_box_aspect((1, 1, 1))
    ax.set_axis_off()


def signed_norm(lim):
    lim = float(lim) if np.isfinite(lim) and lim > 0 else 1.0
    return matplotlib.colors.Normalize(vmin=-lim, vmax=lim)


def colorbar(fig, norm, ax, label, cmap=SIGNED_CMAP, **kw):
    sm = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
    return fig.colorbar(sm, ax=ax, label=label, **kw)


def folded_surfaces(f, save):
    if "render/members" not in f:
        return
    g = f["render/members"]
    names = sorted(g.keys(), key=lambda k: (g[k].attrs["b"], g[k].attrs["a"]))
    if not names:
        return
    avals = sorted({float(g[k].attrs["a"]) for k in names})
    bvals = sorted({float(g[k].attrs["b"]) for k in names}, reverse=True)
    tex = g.attrs.get("texture", "curvature")
    tex = tex.decode() if isinstance(tex, bytes) else str(tex)
    lim = max(float(np.nanpercentile(np.abs(g[k]["texture"][()]), 98)) for k in names)
    norm = signed_norm(lim)
    fig = plt.figure(figsize=(3.3 * len(avals) + 1.2, 3.1 * len(bvals)))
    axes = []
    for k in names:
        a, b = float(g[k].attrs["a"]), float(g[k].attrs["b"])
        idx = bvals.index(b) * len(avals) + avals.index(a) + 1
        ax = fig.add_subplot(len(bvals), len(avals), idx, projection="3d")
        draw_surface(ax, g[k]["positions"][()], g[k]["triangles"][()], g[k]["texture"][()], norm)
        ax.set_title(f"a = {a:g}, b = {b:g}", fontsize=9)
        axes.append(ax)
    unit = TEXTURE_UNITS.get(tex, "")
    label = f"{TEXTURE_NAMES.get(tex, tex)}" + (f" ({unit})" if unit else "") + ", smoothed; clipped at the 98th percentile of |value|"
    colorbar(fig, norm, axes, label, shrink=0.6, extend="both")
    step = int(g.attrs.get("step", -1))
    fig.suptitle(f"Surfaces at step {step} mapped back by $M_{{ab}}^{{-1}}$, coloured by {tex}\n(same colour scale in every panel; {view_text()})")
    save(fig, "folded_surfaces")


def eigenfunctions(f, save):
    if "render/eigen" not in f:
        return
    g = f["render/eigen"]
    rows = [k for k in ("smooth", "folded") if k in g]
    if not rows:
        return
    fig = plt.figure(figsize=(17, 3.2 * len(rows)))
    for r, k in enumerate(rows):
        V = g[k]["positions"][()]
        F = g[k]["triangles"][()]
        U = g[k]["eigenvectors"][()]  # [6, nV]: u1..u6
        chosen = set(int(x) for x in g[k]["selected"][()]) if "selected" in g[k] else set()
        step = g[k].attrs.get("step", -1)
        for j in range(min(6, U.shape[0])):
            ax = fig.add_subplot(len(rows), 6, r * 6 + j + 1, projection="3d")
            u = U[j]
            norm = signed_norm(np.abs(u).max())
            draw_surface(ax, V, F, u, norm)
            mark = " [selected]" if (j + 1) in chosen else ""
            ax.set_title(f"{k} (step {step}): u{j + 1}{mark}", fontsize=8, color="darkred" if mark else "k")
            cb = colorbar(fig, norm, ax, "1/length", shrink=0.55, pad=0.02)
            cb.ax.tick_params(labelsize=6)
            cb.set_label("1/length", fontsize=7)
    fig.suptitle("Six first non-trivial Laplace-Beltrami eigenfunctions of the reference surface "
                 f"(M-orthonormal; blue -, red +; selected ones marked)\n{view_text()}")
    save(fig, "eigenfunctions")


def parse_formats(text):
    out = []
    for fmt in text.split(","):
        fmt = fmt.strip().lower()
        if fmt not in FORMATS:
            raise argparse.ArgumentTypeError(f"format '{fmt}' is not one of {', '.join(FORMATS)}")
        if fmt in out:
            raise argparse.ArgumentTypeError(f"format '{fmt}' is given twice")
        out.append(fmt)
    return out


def parse_dpi(text):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not an integer") from None
    if not 50 <= v <= 1200:
        raise argparse.ArgumentTypeError(f"{v} is outside 50..1200")
    return v


def open_summary(path):
    if not os.path.isfile(path):
        fail(f"{path}: no such file")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        fail(f"{path}: not an HDF5 file ({e})")
    if int(f.attrs.get("complete", 0)) != 1:
        fail(f"{path}: incomplete (the study that wrote it was interrupted); rerun the study")
    needs = ("steps", "corr") if ("grid/axes" in f and "grid/a" not in f) else ("grid/a", "grid/b", "steps", "corr")
    for need in needs:
        if need not in f:
            fail(f"{path}: missing /{need}; is this a cortexfold study summary?")
    return f


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("summary")
    ap.add_argument("--outdir", default=None, help="folder for the figures (default: <summary folder>/figures)")
    ap.add_argument("--format", type=parse_formats, default=["png"], help="comma-separated: png, pdf, svg [png]")
    ap.add_argument("--dpi", type=parse_dpi, default=150, help="raster resolution, 50..1200 [150]")
    args = ap.parse_args()
    outdir = args.outdir or os.path.join(os.path.dirname(os.path.abspath(args.summary)), "figures")
    with open_summary(args.summary) as f:
        os.makedirs(outdir, exist_ok=True)
        save = Saver(outdir, args.format, args.dpi)
        if "grid/a" not in f and "grid/axes" in f:  # a grid over model keys: scripts/plot_axes.py
            import plot_axes  # beside this script (installed with it)

            # plot_axes saves by path; the Saver writes every requested format of the same stem
            plot_axes.plot_axes(f, outdir, lambda fig, path: save(fig, os.path.splitext(os.path.basename(path))[0]))
            eigenfunctions(f, save)
        else:
            for figure in (heatmaps, frob_plot, frob_grid, folded_surfaces, eigenfunctions):
                figure(f, save)
    print(f"{len(save.written)} figure files in {outdir}")


if __name__ == "__main__":
    main()
