#!/usr/bin/python3
"""Bitwise comparison of the simulation results in two cortexfold HDF5 files.

    /usr/bin/python3 scripts/h5same.py A.h5 B.h5 [--group /snapshots] [--group /corr ...]

Compares every dataset (values and shapes, NaN == NaN) and every numeric attribute under the
given groups (default: /snapshots, /mesh, /perturbation). Attributes that record when or how a
file was made (provenance on "/", wall times) are not compared. Exit 0 when identical, 1 with
the first differences listed, 77 when h5py is missing (ctest skip).
"""
import sys

try:
    import h5py
    import numpy as np
except ImportError:
    print("h5same.py: h5py/numpy missing: run with /usr/bin/python3", file=sys.stderr)
    sys.exit(77)

SKIP_ATTRS = {"created_utc", "host", "command_line", "omp_threads", "wall_seconds", "git_hash", "version"}


def items(f, group):
    out = {}
    if group not in f:
        return out
    if isinstance(f[group], h5py.Dataset):
        return {group: f[group]}

    def visit(name, obj):
        out[group + "/" + name] = obj

    f[group].visititems(visit)
    out[group] = f[group]
    return out


def same_array(a, b):
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    if a.dtype.kind == "f":
        return np.array_equal(a.view(np.uint64 if a.dtype.itemsize == 8 else np.uint32),
                              b.view(np.uint64 if b.dtype.itemsize == 8 else np.uint32))
    return np.array_equal(a, b)


def main():
    args = sys.argv[1:]
    groups = []
    files = []
    i = 0
    while i < len(args):
        if args[i] == "--group":
            groups.append(args[i + 1])
            i += 2
        else:
            files.append(args[i])
            i += 1
    if len(files) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    groups = groups or ["/snapshots", "/mesh", "/perturbation"]
    diffs = []
    with h5py.File(files[0], "r") as fa, h5py.File(files[1], "r") as fb:
        for g in groups:
            ia, ib = items(fa, g), items(fb, g)
            if set(ia) != set(ib):
                diffs.append(f"{g}: objects differ: only in A {sorted(set(ia) - set(ib))[:5]}, only in B {sorted(set(ib) - set(ia))[:5]}")
                continue
            for name in sorted(ia):
                oa, ob = ia[name], ib[name]
                if isinstance(oa, h5py.Dataset):
                    if not same_array(np.asarray(oa[()]), np.asarray(ob[()])):
                        diffs.append(f"{name}: dataset values differ")
                for k in set(oa.attrs) | set(ob.attrs):
                    if k in SKIP_ATTRS:
                        continue
                    if k not in oa.attrs or k not in ob.attrs:
                        diffs.append(f"{name}@{k}: attribute missing in one file")
                        continue
                    va, vb = np.asarray(oa.attrs[k]), np.asarray(ob.attrs[k])
                    if va.dtype.kind in "fiu" and not same_array(va, vb):
                        diffs.append(f"{name}@{k}: {va} != {vb}")
    if diffs:
        print(f"h5same.py: {files[0]} and {files[1]} differ:", file=sys.stderr)
        for d in diffs[:20]:
            print("  " + d, file=sys.stderr)
        sys.exit(1)
    print(f"identical ({', '.join(groups)})")


if __name__ == "__main__":
    main()
