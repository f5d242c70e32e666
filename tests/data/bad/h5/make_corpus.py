#!/usr/bin/python3
"""Writes the damaged results of tests/data/bad/h5/MANIFEST.tsv into OUTDIR, each a copy of
GOOD (a complete `cortexfold simulate` result with a snapshot at step 0) with one mutation:
  truncated_surface_positions.h5   /snapshots/000000/surface_positions loses its last 5 rows
  surface_positions_two_columns.h5 /snapshots/000000/surface_positions keeps columns x, y only
  huge_triangles_local.h5          /mesh/surface/triangles_local declared [2^40 x 3] int32
                                   (chunked, no chunk written: the file stays small)
  large_triangles_local.h5         the same, declared [2^28 x 3] int32 (3 GiB)
usage: make_corpus.py GOOD OUTDIR"""
import shutil
import sys

import h5py

good, outdir = sys.argv[1], sys.argv[2]


def mutate(name, fn):
    path = f"{outdir}/{name}"
    shutil.copyfile(good, path)
    with h5py.File(path, "r+") as f:
        fn(f)


def replace(f, path, data=None, shape=None, dtype=None):
    attrs = dict(f[path].attrs)
    del f[path]
    if data is not None:
        d = f.create_dataset(path, data=data)
    else:
        d = f.create_dataset(path, shape=shape, dtype=dtype, chunks=(1024, 3))
    for k, v in attrs.items():
        d.attrs[k] = v


sp = "/snapshots/000000/surface_positions"
tri = "/mesh/surface/triangles_local"
mutate("truncated_surface_positions.h5", lambda f: replace(f, sp, data=f[sp][:-5]))
mutate("surface_positions_two_columns.h5", lambda f: replace(f, sp, data=f[sp][:, :2]))
mutate("huge_triangles_local.h5", lambda f: replace(f, tri, shape=(2**40, 3), dtype="int32"))
mutate("large_triangles_local.h5", lambda f: replace(f, tri, shape=(2**28, 3), dtype="int32"))
