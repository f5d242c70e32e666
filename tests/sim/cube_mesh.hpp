#pragma once
// Structured cube meshes for the host-side simulation tests.
#include <string>
#include <utility>

#include "host/mesh/tet_mesh.hpp"

namespace cf::test {

// [-1,1]^3 grid of n^3 cubes, 6 tets each (Kuhn split), every tet oriented positive.
inline TetMesh kuhn_cube(int n) {
  TetMesh m;
  const int np = n + 1;
  m.nodes.resize(np * np * np, 3);
  auto id = [&](int i, int j, int k) { return (k * np + j) * np + i; };
  for (int k = 0; k < np; ++k)
    for (int j = 0; j < np; ++j)
      for (int i = 0; i < np; ++i) m.nodes.row(id(i, j, k)) << -1 + 2.0 * i / n, -1 + 2.0 * j / n, -1 + 2.0 * k / n;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  m.tets.resize(static_cast<Eigen::Index>(6) * n * n * n, 4);
  Eigen::Index e = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& p : perms) {
          int c[3] = {0, 0, 0};
          index_t v[4];
          v[0] = id(i, j, k);
          for (int s = 0; s < 3; ++s) {
            c[p[s]] = 1;
            v[s + 1] = id(i + c[0], j + c[1], k + c[2]);
          }
          const real_t vol = signed_tet_volume(m.nodes.row(v[0]).transpose(), m.nodes.row(v[1]).transpose(),
                                               m.nodes.row(v[2]).transpose(), m.nodes.row(v[3]).transpose());
          if (vol < 0) std::swap(v[2], v[3]);
          m.tets.row(e++) << v[0], v[1], v[2], v[3];
        }
  m.tet_domain.assign(static_cast<size_t>(m.tets.rows()), 1);
  m.reset_input_ids();
  m.source = "kuhn_cube(" + std::to_string(n) + ")";
  return m;
}

}  // namespace cf::test
