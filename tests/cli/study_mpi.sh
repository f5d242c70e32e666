#!/usr/bin/env bash
# `mpirun -np 2 cortexfold study` shares the members between the ranks, rank 0 merges: the
# summary equals a one-process study's.
source "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
CFG="$CORTEXFOLD_SOURCE_DIR/tests/data/studies/tiny.toml"
command -v mpirun >/dev/null || { echo "SKIP: mpirun not installed (openmpi-bin)"; exit 77; }
"$CF" study --help | grep -q . || exit 1
$PY -c "import h5py" 2>/dev/null || { echo "SKIP: /usr/bin/python3 lacks h5py"; exit 77; }
cd "$SCRATCH"
expect_exit 0 "one-process study" -- "$CF" study "$CFG" --out one --quiet --no-figures
mkdir -p mpi && cp one/reference.mesh mpi/
expect_exit 0 "mpirun -np 2 study" -- env OMP_NUM_THREADS=1 mpirun --allow-run-as-root --oversubscribe -np 2 "$CF" study "$CFG" --out mpi --quiet --no-figures
OUT=$($PY "$CORTEXFOLD_SOURCE_DIR/scripts/h5same.py" one/summary.h5 mpi/summary.h5 --group /corr --group /frob --group /gi --group /status 2>&1) \
  || { echo "FAIL: MPI summary differs: $OUT"; fail=1; }
finish
