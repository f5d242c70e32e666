#!/usr/bin/env bash
# FreeSurfer input from the command line: `info` on a surface written by nibabel (any name,
# recognised by its magic number) shows its anatomy, the RAS offset of its volume geometry and
# the morph files next to it; `info` on a morph file prints count/min/max/mean; `mesh
# from-surface` meshes it; bad files exit 1 naming the file. Skips (77) without nibabel.
source "$(dirname "$0")/common.sh"
cd "$SCRATCH"
if ! /usr/bin/python3 -c 'import nibabel.freesurfer' >/dev/null 2>&1; then
  echo "SKIP: /usr/bin/python3 cannot import nibabel.freesurfer (Debian python3-nibabel)"
  exit 77
fi
# An icosphere of radius 40 mm (2 subdivisions: 162 vertices, 320 triangles, outward), a
# thickness map of one value per vertex and a sulc map of one value too few.
/usr/bin/python3 - <<'EOF' || { echo "FAIL: nibabel could not write the inputs"; exit 1; }
import numpy as np, nibabel.freesurfer as fs
t = (1 + 5 ** 0.5) / 2
v = [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t], [0, -1, -t], [0, 1, -t],
     [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]]
f = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6],
     [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7],
     [9, 8, 1]]
v = [list(np.array(p) / np.linalg.norm(p)) for p in v]
for _ in range(2):
    mid = {}
    def m(a, b):
        k = (min(a, b), max(a, b))
        if k not in mid:
            p = np.array(v[a]) + np.array(v[b])
            v.append(list(p / np.linalg.norm(p)))
            mid[k] = len(v) - 1
        return mid[k]
    f = [g for a, b, c in f for g in ([a, m(a, b), m(c, a)], [b, m(b, c), m(a, b)], [c, m(c, a), m(b, c)],
                                      [m(a, b), m(b, c), m(c, a)])]
v = np.array(v) * 40.0
vi = {'head': np.array([2, 0, 20]), 'valid': '1  # volume info valid', 'filename': 'orig.mgz',
      'volume': np.array([256, 256, 256]), 'voxelsize': np.array([1., 1., 1.]), 'xras': np.array([-1., 0, 0]),
      'yras': np.array([0, 0, -1.]), 'zras': np.array([0, 1., 0]), 'cras': np.array([1.5, -22.25, 17.125])}
fs.write_geometry('lh.pial', v, np.array(f), create_stamp='created by nibabel', volume_info=vi)
fs.write_morph_data('lh.thickness', np.linspace(0.5, 3.0, len(v)).astype(np.float32))
fs.write_morph_data('lh.sulc', np.zeros(len(v) - 1, np.float32))
open('lh.truncated', 'wb').write(open('lh.pial', 'rb').read()[:200])
EOF

expect_exit 0 "info lh.pial" -- "$CF" info lh.pial
expect_out "surface: 162 vertices, 320 triangles" "info lh.pial counts"
expect_out "format: FreeSurfer triangle surface (created by nibabel)" "info lh.pial format"
expect_out "anatomy: structure CortexLeft, secondary Pial, geometric type Anatomical" "info lh.pial anatomy"
expect_out "volume 256 x 256 x 256" "info lh.pial volume geometry"
expect_out "RAS offset (cras; scanner RAS = file coordinates + offset): (1.5, -22.25, 17.125) mm" "info lh.pial cras"
expect_out "morph file: ./lh.thickness (162 values, one per vertex)" "info lh.pial lists lh.thickness"
expect_out "morph file: ./lh.sulc (161 values, NOT one per vertex of the 162 of this surface)" "info lh.pial lh.sulc"
expect_out "closed oriented manifold: yes; components: 1" "info lh.pial manifold"

expect_exit 0 "info lh.thickness" -- "$CF" info lh.thickness
expect_out "FreeSurfer morph file (new format): 162 values (one per vertex), face count 0" "info lh.thickness header"
expect_out "min 0.5  max 3  mean 1.75" "info lh.thickness statistics"

expect_exit 1 "info lh.truncated" -- "$CF" info lh.truncated
expect_out "lh.truncated: 162 vertices and 320 faces need 5784 bytes after the header" "truncated surface message"

expect_exit 0 "mesh from-surface lh.pial" -- timeout 120 "$CF" mesh from-surface lh.pial --size 0 -o lh.mesh
expect_exit 0 "info lh.mesh" -- "$CF" info lh.mesh
expect_out "bounding box (input units): [-40, 40] x [-40, 40] x [-40, 40]" "the mesh keeps the surface in its millimetres"
finish
