#pragma once
// Hand-made meshes for the kernel tests: a single tet and structured boxes of cubes split into
// 6 tets (Kuhn split along the 000-111 diagonal, conforming), with the boundary extracted here
// (kernels tests link the kernels only).
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "kernels/solver.hpp"

namespace cf::test {

/// Fills surf_to_node / surf_faces from the tets (faces in exactly one tet, outward), and
/// node_normal with area-weighted vertex normals (interior nodes: their nearest... here simply
/// the normal of the surface node with the same index order is not needed: interior nodes get
/// the normal `interior_normal`).
inline void add_boundary(SolverMesh& m, const Vec3& interior_normal = Vec3(0, 0, 1)) {
  const index_t nn = static_cast<index_t>(m.x0.size() / 3);
  std::map<std::array<index_t, 3>, std::pair<int, std::array<index_t, 3>>> faces;
  static const int fl[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};  // outward for positive tets
  for (size_t e = 0; e < m.tets.size() / 4; ++e)
    for (const auto& f : fl) {
      std::array<index_t, 3> t{m.tets[4 * e + f[0]], m.tets[4 * e + f[1]], m.tets[4 * e + f[2]]};
      auto key = t;
      std::sort(key.begin(), key.end());
      auto& slot = faces[key];
      slot.first++;
      slot.second = t;
    }
  std::vector<index_t> node_to_surf(static_cast<size_t>(nn), -1);
  m.surf_to_node.clear();
  m.surf_faces.clear();
  for (const auto& [k, v] : faces) {
    if (v.first != 1) continue;
    for (index_t n : v.second) {
      if (node_to_surf[static_cast<size_t>(n)] < 0) {
        node_to_surf[static_cast<size_t>(n)] = static_cast<index_t>(m.surf_to_node.size());
        m.surf_to_node.push_back(n);
      }
      m.surf_faces.push_back(node_to_surf[static_cast<size_t>(n)]);
    }
  }
  std::vector<Vec3> nrm(static_cast<size_t>(nn), Vec3::Zero());
  auto X = [&](index_t n) { return Vec3(m.x0[3 * n], m.x0[3 * n + 1], m.x0[3 * n + 2]); };
  for (size_t f = 0; f < m.surf_faces.size() / 3; ++f) {
    const index_t a = m.surf_to_node[m.surf_faces[3 * f]], b = m.surf_to_node[m.surf_faces[3 * f + 1]],
                  c = m.surf_to_node[m.surf_faces[3 * f + 2]];
    const Vec3 n = (X(b) - X(a)).cross(X(c) - X(a));  // |n| = 2 area: area weighting
    nrm[a] += n;
    nrm[b] += n;
    nrm[c] += n;
  }
  m.node_normal.assign(3 * static_cast<size_t>(nn), 0.0);
  for (index_t i = 0; i < nn; ++i) {
    Vec3 n = nrm[i].norm() > 0 ? nrm[i].normalized() : interior_normal;
    for (int d = 0; d < 3; ++d) m.node_normal[3 * i + d] = n(d);
  }
}

/// Box [0,lx]x[0,ly]x[0,lz] of nx*ny*nz cubes, 6 tets each; depth = 0, gr = 1 everywhere.
inline SolverMesh make_box(int nx, int ny, int nz, double lx, double ly, double lz, Vec3 origin = Vec3::Zero()) {
  SolverMesh m;
  auto id = [&](int i, int j, int k) { return static_cast<index_t>((k * (ny + 1) + j) * (nx + 1) + i); };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        m.x0.push_back(origin(0) + lx * i / nx);
        m.x0.push_back(origin(1) + ly * j / ny);
        m.x0.push_back(origin(2) + lz * k / nz);
      }
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& p : perms) {
          int c[3] = {0, 0, 0};
          std::array<index_t, 4> t;
          t[0] = id(i, j, k);
          for (int s = 0; s < 3; ++s) {
            c[p[s]] = 1;
            t[s + 1] = id(i + c[0], j + c[1], k + c[2]);
          }
          auto X = [&](index_t n) { return Vec3(m.x0[3 * n], m.x0[3 * n + 1], m.x0[3 * n + 2]); };
          const double v = (X(t[1]) - X(t[0])).dot((X(t[2]) - X(t[0])).cross(X(t[3]) - X(t[0])));
          if (v < 0) std::swap(t[2], t[3]);
          m.tets.insert(m.tets.end(), t.begin(), t.end());
        }
  const size_t nn = m.x0.size() / 3;
  m.depth.assign(nn, 0.0);
  m.gr.assign(nn, 1.0);
  add_boundary(m);
  return m;
}

inline SolverMesh make_single_tet() {
  SolverMesh m;
  m.x0 = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  m.tets = {0, 1, 2, 3};
  m.depth.assign(4, 0.0);
  m.gr.assign(4, 1.0);
  add_boundary(m);
  return m;
}

/// Parameters for small test meshes: growth off, contact off, no damping unless set.
inline SolverParams test_params(double a) {
  SolverParams p;
  p.a = a;
  p.growth.enabled = false;
  p.contact.enabled = false;
  p.gamma = 0.0;
  return p;
}

inline double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

inline Mat3 random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> N(0, 1);
  Eigen::Quaterniond q(N(rng), N(rng), N(rng), N(rng));
  return q.normalized().toRotationMatrix();
}

inline std::vector<real_t> perturbed(const std::vector<real_t>& x, double amp, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-amp, amp);
  std::vector<real_t> y = x;
  for (auto& v : y) v += U(rng);
  return y;
}

}  // namespace cf::test
