#!/usr/bin/env bash
# A small gzip GIFTI whose Dim attributes honestly declare a huge array (a decompression bomb:
# 48 MiB of zeros in ~50 KiB) is refused before it is inflated when the decoded arrays would
# exceed the memory bound (CORTEXFOLD_MEMORY_LIMIT, else MemAvailable), naming the file, the
# array and the bound, exit 1; with a bound that fits it is read (and then refused for what it
# is: every vertex at the origin). A normal gzip GIFTI is read under the same bound.
source "$(dirname "$0")/common.sh"
cd "$SCRATCH"
/usr/bin/python3 - <<'PY'
import base64, zlib
nv = 4_000_000
pts = base64.b64encode(zlib.compress(bytes(12 * nv), 9)).decode()
tri = base64.b64encode(zlib.compress(b"\0\0\0\0\1\0\0\0\2\0\0\0", 9)).decode()
def da(intent, dtype, d0, data):
    return (f'<DataArray Intent="{intent}" DataType="{dtype}" ArrayIndexingOrder="RowMajorOrder" '
            f'Dimensionality="2" Dim0="{d0}" Dim1="3" Encoding="GZipBase64Binary" Endian="LittleEndian" '
            f'ExternalFileName="" ExternalFileOffset=""><Data>{data}</Data></DataArray>')
open("bomb.surf.gii", "w").write('<?xml version="1.0" encoding="UTF-8"?>\n<GIFTI Version="1.0" NumberOfDataArrays="2">\n'
    + da("NIFTI_INTENT_POINTSET", "NIFTI_TYPE_FLOAT32", nv, pts) + "\n"
    + da("NIFTI_INTENT_TRIANGLE", "NIFTI_TYPE_INT32", 1, tri) + "\n</GIFTI>\n")
PY
size=$(stat -c %s bomb.surf.gii)
[ "$size" -lt 200000 ] || { echo "FAIL: the bomb is $size bytes, expected < 200 kB"; fail=1; }
expect_exit 1 "bomb under a 16M bound" -- env CORTEXFOLD_MEMORY_LIMIT=16M "$CF" info bomb.surf.gii
expect_out "bomb.surf.gii:3: DataArray 'NIFTI_INTENT_POINTSET' (12000000 values of NIFTI_TYPE_FLOAT32)" "names file, line and array"
expect_out "more than CORTEXFOLD_MEMORY_LIMIT allows (16 MiB)" "names the bound"
expect_out "decompression bomb" "says what it may be"
expect_exit 1 "bomb under a 1G bound: inflated, then refused as collapsed" -- env CORTEXFOLD_MEMORY_LIMIT=1G "$CF" info bomb.surf.gii
expect_out "below the minimum extent" "read and checked"
expect_exit 0 "normal gzip GIFTI under a 16M bound" -- env CORTEXFOLD_MEMORY_LIMIT=16M "$CF" info "${CORTEXFOLD_SOURCE_DIR}/tests/data/good/gifti_nibabel_gzip.surf.gii"
finish
