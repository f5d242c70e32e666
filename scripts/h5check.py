#!/usr/bin/python3
"""Independent checker of cortexfold HDF5 results and their XDMF sidecars.

Runs under /usr/bin/python3 (Debian's python3-h5py / numpy live there). Used by
tests/output and handy by hand:

  h5check.py xml  RUN.xdmf [--times T0,T1,...]   XML well-formed + XDMF structure (no h5py)
  h5check.py xdmf RUN.xdmf                        every HDF DataItem: dataset exists, shape and
                                                  dtype as the XDMF states (needs h5py)
  h5check.py schema FILE.h5                       complete flag and the layout of the file's kind
                                                  as in docs/hdf5-schema.md: result (/mesh,
                                                  /snapshots, /perturbation, /analysis),
                                                  checkpoint, comparison (needs h5py)
  h5check.py dump RUN.h5                          tree with shapes, dtypes and attributes

Exit codes: 0 ok, 1 check failed (messages on stderr), 2 usage, 77 h5py missing (skip).
"""
import argparse
import os
import sys
import xml.etree.ElementTree as ET

SKIP = 77


def fail(msg):
    print("h5check: FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def need_h5py():
    try:
        import h5py  # noqa: F401
        import numpy  # noqa: F401
    except ImportError as e:
        print("h5check: h5py/numpy missing (%s): skipped" % e, file=sys.stderr)
        sys.exit(SKIP)


def data_items(root):
    """Yields (DataItem element, its path of grid names) for every DataItem."""
    def walk(el, names):
        if el.tag == "Grid":
            names = names + [el.get("Name", "?")]
        if el.tag == "DataItem":
            yield el, "/".join(names)
        for ch in el:
            yield from walk(ch, names)
    yield from walk(root, [])


def parse_dims(item, where):
    text = item.get("Dimensions")
    if not text:
        fail("%s: DataItem without Dimensions" % where)
    try:
        dims = tuple(int(x) for x in text.split())
    except ValueError:
        fail("%s: bad Dimensions '%s'" % (where, text))
    return dims


def check_xml(path, times):
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        fail("%s: not well-formed XML: %s" % (path, e))
    if root.tag != "Xdmf" or root.get("Version") != "3.0":
        fail("%s: root is <%s Version=%s>, expected <Xdmf Version=\"3.0\">" % (path, root.tag, root.get("Version")))
    domain = root.find("Domain")
    if domain is None:
        fail("%s: no <Domain>" % path)
    for item, where in data_items(root):
        if item.get("Format") != "HDF":
            fail("%s: %s: DataItem Format is %s, expected HDF" % (path, where, item.get("Format")))
        text = (item.text or "").strip()
        if ":" not in text:
            fail("%s: %s: DataItem '%s' is not FILE:/dataset" % (path, where, text))
        parse_dims(item, where)
    # Every uniform grid: topology NumberOfElements equals the first dimension of its
    # connectivity; volume is Tetrahedron, surface is Triangle, geometry #points x 3.
    n_uniform = 0
    for g in root.iter("Grid"):
        if g.get("GridType", "Uniform") != "Uniform":
            continue
        n_uniform += 1
        name = g.get("Name")
        t = g.find("Topology")
        x = g.find("Geometry/DataItem")
        if t is None or t.find("DataItem") is None or x is None:
            fail("%s: uniform grid %s lacks Topology or Geometry data" % (path, name))
        want = {"volume": "Tetrahedron", "surface": "Triangle"}.get(name)
        if want is None or t.get("TopologyType") != want:
            fail("%s: grid %s has topology %s" % (path, name, t.get("TopologyType")))
        n = int(t.get("NumberOfElements", "-1"))
        dims = parse_dims(t.find("DataItem"), name)
        per = {"Tetrahedron": 4, "Triangle": 3}[want]
        if dims != (n, per):
            fail("%s: grid %s: %s topology with NumberOfElements=%d but connectivity %s"
                 % (path, name, want, n, dims))
        gd = parse_dims(x, name)
        if len(gd) != 2 or gd[1] != 3:
            fail("%s: grid %s geometry is %s, expected #points x 3" % (path, name, gd))
    # Top level: one Temporal collection per entity (surface, volume), each holding Uniform
    # grids of the entity's own name with strictly increasing <Time>.
    top = domain.findall("Grid")
    if not top:
        fail("%s: no grid in the Domain" % path)
    names = [g.get("Name") for g in top]
    if len(set(names)) != len(names) or not set(names) <= {"surface", "volume"}:
        fail("%s: top-level grids %s, expected one each of surface and volume" % (path, names))
    found = set()
    for c in top:
        if c.get("GridType") != "Collection" or c.get("CollectionType") != "Temporal":
            fail("%s: top-level grid %s is not a Temporal collection" % (path, c.get("Name")))
        ts = []
        for step in c.findall("Grid"):
            if step.get("Name") != c.get("Name"):
                fail("%s: collection %s holds grid %s: names must not change with the step"
                     % (path, c.get("Name"), step.get("Name")))
            tm = step.find("Time")
            if tm is None:
                fail("%s: a step of %s has no <Time>" % (path, c.get("Name")))
            ts.append(float(tm.get("Value")))
        if any(b <= a for a, b in zip(ts, ts[1:])):
            fail("%s: %s: times are not strictly increasing: %s" % (path, c.get("Name"), ts))
        if c.get("Name") == "surface" and times is not None and ts != times:
            fail("%s: surface times %s, expected %s" % (path, ts, times))
        found.update(ts)
    print("h5check: xml ok: %d time steps, %d uniform grids" % (len(found), n_uniform))


def check_xdmf_data(path):
    need_h5py()
    import h5py
    import numpy as np
    root = ET.parse(path).getroot()
    base = os.path.dirname(os.path.abspath(path))
    n_items = 0
    opened = {}
    for item, where in data_items(root):
        text = (item.text or "").strip()
        fname, ds = text.rsplit(":", 1)
        fpath = fname if os.path.isabs(fname) else os.path.join(base, fname)
        if fpath not in opened:
            if not os.path.exists(fpath):
                fail("%s: %s: referenced file %s does not exist" % (path, where, fpath))
            opened[fpath] = h5py.File(fpath, "r")
        f = opened[fpath]
        if ds not in f or not isinstance(f[ds], h5py.Dataset):
            fail("%s: %s: dataset %s is not in %s" % (path, where, ds, fpath))
        d = f[ds]
        dims = parse_dims(item, where)
        if tuple(d.shape) != dims:
            fail("%s: %s: %s has shape %s, XDMF says %s" % (path, where, ds, d.shape, dims))
        kind = {"Float": "f", "Int": "i", "UInt": "u", "Char": "i", "UChar": "u"}[item.get("NumberType", "Float")]
        prec = int(item.get("Precision", "4"))
        if d.dtype.kind != kind or d.dtype.itemsize != prec:
            fail("%s: %s: %s is %s, XDMF says %s%d" % (path, where, ds, d.dtype, kind, 8 * prec))
        n_items += 1
    # Connectivity in range of the geometry it is used with.
    for g in root.iter("Grid"):
        t = g.find("Topology/DataItem")
        x = g.find("Geometry/DataItem")
        if t is None or x is None:
            continue
        def load(it):
            fname, ds = it.text.strip().rsplit(":", 1)
            fpath = fname if os.path.isabs(fname) else os.path.join(base, fname)
            return opened[fpath][ds][()]
        conn, geo = load(t), load(x)
        if conn.size and (conn.min() < 0 or conn.max() >= geo.shape[0]):
            fail("%s: grid %s: connectivity range [%d, %d] outside %d points"
                 % (path, g.get("Name"), conn.min(), conn.max(), geo.shape[0]))
        if not np.all(np.isfinite(geo)):
            fail("%s: grid %s: non-finite coordinates" % (path, g.get("Name")))
    for f in opened.values():
        f.close()
    print("h5check: xdmf ok: %d data items match their datasets" % n_items)


def check_schema(path):
    need_h5py()
    import h5py
    import numpy as np
    with h5py.File(path, "r") as f:
        if int(f.attrs.get("complete", 0)) != 1:
            fail("%s: root attribute complete != 1" % path)
        if "version" in f.attrs:  # provenance written: all of it must be there
            keys = ("version", "git_hash", "host", "created_utc", "omp_threads", "command_line")
            missing = [k for k in keys if k not in f.attrs]
            if missing:
                fail("%s: provenance attributes missing: %s" % (path, missing))
        if "mesh" in f:
            m = f["mesh"]
            nodes, tets = m["nodes"], m["tets"]
            if nodes.ndim != 2 or nodes.shape[1] != 3 or nodes.dtype != np.float64:
                fail("%s: /mesh/nodes is %s %s" % (path, nodes.shape, nodes.dtype))
            if tets.ndim != 2 or tets.shape[1] != 4 or tets.dtype != np.int32:
                fail("%s: /mesh/tets is %s %s" % (path, tets.shape, tets.dtype))
            N, T = nodes.shape[0], tets.shape[0]
            for name, n in (("node_input_id", N), ("tet_input_id", T), ("tet_domain", T)):
                if m[name].shape != (n,) or m[name].dtype != np.int32:
                    fail("%s: /mesh/%s is %s %s, expected (%d,) int32" % (path, name, m[name].shape, m[name].dtype, n))
            t = tets[()]
            if t.size and (t.min() < 0 or t.max() >= N):
                fail("%s: /mesh/tets indices outside [0, %d)" % (path, N))
            if m["normalization/center"].shape != (3,) or "scale" not in m["normalization"].attrs:
                fail("%s: /mesh/normalization incomplete" % path)
            V = None
            if "surface" in m:
                s = m["surface"]
                sn = s["nodes"][()]
                loc = s["triangles_local"][()]
                vol = s["triangles"][()]
                V = sn.shape[0]
                if loc.shape != vol.shape or loc.ndim != 2 or loc.shape[1] != 3:
                    fail("%s: surface triangle arrays %s vs %s" % (path, loc.shape, vol.shape))
                if loc.size and not np.array_equal(sn[loc], vol):
                    fail("%s: /mesh/surface/triangles != nodes[triangles_local]" % path)
            if "snapshots" in f:
                attrs = ("step", "t", "dt", "alpha", "H", "elastic_energy", "kinetic_energy",
                         "inverted", "area", "volume", "gi")
                for name, g in f["snapshots"].items():
                    missing = [a for a in attrs if a not in g.attrs]
                    if missing:
                        fail("%s: /snapshots/%s lacks attributes %s" % (path, name, missing))
                    if int(g.attrs["step"]) != int(name):
                        fail("%s: /snapshots/%s has step %s" % (path, name, g.attrs["step"]))
                    sp = g["surface_positions"]
                    if sp.dtype != np.float64 or sp.ndim != 2 or sp.shape[1] != 3 or (V is not None and sp.shape[0] != V):
                        fail("%s: /snapshots/%s/surface_positions is %s %s" % (path, name, sp.shape, sp.dtype))
                    if "node_positions" in g and g["node_positions"].shape != (N, 3):
                        fail("%s: /snapshots/%s/node_positions is %s" % (path, name, g["node_positions"].shape))
        kind = "other"
        if "perturbation" in f:
            check_perturbation(path, f)
        if "checkpoint" in f:
            kind = "checkpoint"
            check_checkpoint(path, f)
        elif "correlation" in f:
            kind = "comparison"
            check_comparison(path, f)
        elif "mesh" in f:
            kind = "result"
            if "analysis" in f:
                V = f["mesh/surface/nodes"].shape[0] if "surface" in f["mesh"] else None
                for name, g in f["analysis"].items():
                    where = "/analysis/" + name
                    if not (name.isdigit() and "snapshots" in f and name in f["snapshots"]):
                        fail("%s: %s has no snapshot /snapshots/%s" % (path, where, name))
                    status = str(g.attrs.get("status", ""))
                    if status.startswith("INPUT: ") and "textures" not in g:
                        continue  # a surface refused by the input checks: status only
                    check_surface_analysis(path, f, where, V)
                    if "mapped_back" not in g.attrs:
                        fail("%s: %s lacks attribute mapped_back" % (path, where))
    print("h5check: schema ok: %s (kind %s)" % (path, kind))


def need_attrs(path, obj, where, names):
    missing = [a for a in names if a not in obj.attrs]
    if missing:
        fail("%s: %s lacks attributes %s" % (path, where, missing))


def need_dataset(path, f, p, shape, kind, size=8):
    """Dataset p exists with `shape` (None entries: any length) and dtype kind/size."""
    if p not in f or not hasattr(f[p], "shape"):
        fail("%s: dataset %s missing" % (path, p))
    d = f[p]
    if len(d.shape) != len(shape) or any(w is not None and g != w for g, w in zip(d.shape, shape)):
        fail("%s: %s has shape %s, expected %s" % (path, p, d.shape, shape))
    if d.dtype.kind != kind or d.dtype.itemsize != size:
        fail("%s: %s is %s, expected %s%d" % (path, p, d.dtype, kind, 8 * size))
    return d


def check_perturbation(path, f):
    need_dataset(path, f, "/perturbation/M", (3, 3), "f")
    need_dataset(path, f, "/perturbation/M_inv", (3, 3), "f")
    need_attrs(path, f["perturbation"], "/perturbation", ("a", "b"))


def check_checkpoint(path, f):
    g = f["checkpoint"]
    need_attrs(path, g, "/checkpoint", ("t", "step", "dt", "num_nodes", "num_tets", "config_json"))
    n = int(g.attrs["num_nodes"])
    need_dataset(path, f, "/checkpoint/x", (n, 3), "f")
    need_dataset(path, f, "/checkpoint/v", (n, 3), "f")
    if "snapshots" in f:
        for name, s in f["snapshots"].items():
            need_attrs(path, s, "/snapshots/" + name, ("step", "t", "dt", "alpha", "H", "elastic_energy",
                                                       "kinetic_energy", "inverted", "area", "volume", "gi"))
            need_dataset(path, f, "/snapshots/%s/surface_positions" % name, (None, 3), "f")


def check_surface_analysis(path, f, g, V):
    """One analysed surface (docs/hdf5-schema.md section 3) at group g; V: #vertices or None."""
    need_attrs(path, f[g], g, ("source", "status", "area", "volume", "hull_area", "gyrification_index",
                               "degenerate_triangles", "clamped_triangles"))
    a1 = need_dataset(path, f, g + "/textures/A1", (V,), "f")
    V = a1.shape[0]
    need_dataset(path, f, g + "/textures/A1_curv", (V,), "f")
    need_dataset(path, f, g + "/textures/A2", (V,), "f")
    smoothed = [k for k in f[g + "/textures"].keys() if k.endswith("_smoothed")]
    if len(smoothed) != 1 or smoothed[0][:-len("_smoothed")] not in ("A1", "A1curv", "A2"):
        fail("%s: %s/textures holds %s, expected one <A1|A1curv|A2>_smoothed" % (path, g, smoothed))
    sm = g + "/textures/" + smoothed[0]
    need_dataset(path, f, sm, (V,), "f")
    need_attrs(path, f[sm], sm, ("T", "steps"))
    k = need_dataset(path, f, g + "/eigen/values", (None,), "f").shape[0]
    need_dataset(path, f, g + "/eigen/vectors", (V, k), "f")
    need_attrs(path, f[g + "/eigen"], g + "/eigen", ("mass", "shift", "tol", "n_requested", "backend",
                                                     "max_residual", "orthonormality_error", "lambda0_ratio"))
    need_dataset(path, f, g + "/sphere/nodal_domains", (None,), "i", 4)
    need_dataset(path, f, g + "/sphere/selected", (3,), "i", 4)
    need_dataset(path, f, g + "/sphere/signs", (3,), "i", 4)
    need_dataset(path, f, g + "/sphere/corr", (3,), "f")
    if "coords" in f[g + "/sphere"]:
        need_dataset(path, f, g + "/sphere/coords", (V, 3), "f")
    need_attrs(path, f[g + "/sphere"], g + "/sphere", ("status", "flipped", "flipped_area_fraction", "degree",
                                                       "min_spherical_area", "max_spherical_area", "gate_passed"))
    return V


def check_comparison(path, f):
    VA = check_surface_analysis(path, f, "/A", None)
    VB = check_surface_analysis(path, f, "/B", None)
    c = f["correlation"]
    need_attrs(path, c, "/correlation", ("plain_ab", "area_ab", "plain_ba", "area_ba", "texture", "T", "status"))
    if "status" not in f.attrs:
        fail("%s: root attribute status missing" % path)
    if "a_on_b" in c:
        need_dataset(path, f, "/correlation/a_on_b", (VB,), "f")
        need_dataset(path, f, "/correlation/b_on_a", (VA,), "f")
        need_attrs(path, c, "/correlation", ("fallbacks_ab", "fallbacks_ba"))


def dump(path):
    need_h5py()
    import h5py

    def show(name, obj):
        if isinstance(obj, h5py.Dataset):
            print("%s  %s %s  %s" % ("/" + name, obj.shape, obj.dtype, obj.compression or ""))
        else:
            print("/" + name + "/")
        for k, v in obj.attrs.items():
            print("    @%s = %r" % (k, v))
    with h5py.File(path, "r") as f:
        show("", f)
        f.visititems(show)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mode", choices=["xml", "xdmf", "schema", "dump"])
    ap.add_argument("file")
    ap.add_argument("--times", help="comma-separated expected Time values (xml mode)")
    a = ap.parse_args()
    if a.mode == "xml":
        times = [float(x) for x in a.times.split(",")] if a.times else None
        check_xml(a.file, times)
    elif a.mode == "xdmf":
        check_xml(a.file, None)
        check_xdmf_data(a.file)
    elif a.mode == "schema":
        check_schema(a.file)
    else:
        dump(a.file)


if __name__ == "__main__":
    main()
