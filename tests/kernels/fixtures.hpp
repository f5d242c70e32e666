#pragma once
// Hand-made meshes for the kernel tests: a single tet and structured boxes of cubes split into
// 6 tets (Kuhn split along the 000-111 diagonal, conforming), with the boundary extracted here
// (kernels tests link the kernels only); and the checks every material law passes (P = dW/dF,
// element forces = -dE/dx, rigid motions).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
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

/// dW/dF of `law` by central differences of its energy, step h in every entry of F.
template <class Law>
Mat3 fd_stress(const Law& law, const Mat3& F, real_t mu, real_t h) {
  Mat3 P;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      Mat3 Fp = F, Fm = F;
      Fp(r, c) += h;
      Fm(r, c) -= h;
      P(r, c) = (law.energy(Fp, mu) - law.energy(Fm, mu)) / (2 * h);
    }
  return P;
}

/// P = dW/dF (tol 1e-6) on 50 draws F = U diag(s1, s2, s3) V^T with s1 < eps (possibly
/// negative: inverted) and distinct values, all on the law's inverted branch; *tested counts the
/// draws checked.
template <class Law>
void expect_stress_is_energy_gradient_inverted_branch(const Law& law, int* tested) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> S(0.3, 1.6), S1(-0.6, 0.09);
  *tested = 0;
  for (int it = 0; it < 50; ++it) {
    const Vec3 s(S1(rng), S(rng), S(rng));
    if (std::abs(s(1) - s(2)) < 0.05 || std::abs(s(0)) < 1e-3) continue;
    const Mat3 F = random_rotation(rng) * s.asDiagonal() * random_rotation(rng).transpose();
    ASSERT_FALSE(nh_regular_branch(F, law.eps));
    bool inv = false;
    const Mat3 P = law.stress(F, 1.1, F.determinant(), &inv);
    EXPECT_TRUE(inv);
    const Mat3 Pfd = fd_stress(law, F, 1.1, 1e-6);
    EXPECT_LT((P - Pfd).norm(), 1e-6 * (1 + P.norm())) << "s = " << s.transpose();
    ++*tested;
  }
}

/// Stress and energy are continuous across the branch switch: F with smallest singular value
/// just above and just below eps = 0.1.
template <class Law>
void expect_branches_agree_at_the_switch(const Law& law) {
  std::mt19937 rng(4);
  const Mat3 U = random_rotation(rng), V = random_rotation(rng);
  const Mat3 Fa = U * Vec3(0.1 * (1 + 1e-12), 0.8, 1.3).asDiagonal() * V.transpose();
  const Mat3 Fb = U * Vec3(0.1 * (1 - 1e-12), 0.8, 1.3).asDiagonal() * V.transpose();
  ASSERT_TRUE(nh_regular_branch(Fa, law.eps));
  ASSERT_FALSE(nh_regular_branch(Fb, law.eps));
  EXPECT_LT((law.stress(Fa, 1.0, 0.9) - law.stress(Fb, 1.0, 0.9)).norm(), 1e-7);
  EXPECT_NEAR(law.energy(Fa, 1.0), law.energy(Fb, 1.0), 1e-10);
}

/// f = -dE/dx by central differences of elastic_energy() over every coordinate, within
/// tol * (1 + max |f|); leaves s at state x (at rest). Returns max |f| at x.
inline double expect_forces_are_energy_gradient(GrowthSolver& s, const std::vector<real_t>& x, double tol) {
  const std::vector<real_t> v0(x.size(), 0.0);
  s.set_state(x, v0, s.time(), 0);
  const std::vector<real_t> f = s.f();
  const double h = 1e-6;
  double err = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    auto xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    s.set_state(xp, v0, s.time(), 0);
    const double Ep = s.elastic_energy();
    s.set_state(xm, v0, s.time(), 0);
    const double Em = s.elastic_energy();
    err = std::max(err, std::abs(-(Ep - Em) / (2 * h) - f[i]));
  }
  EXPECT_LT(err, tol * (1 + max_abs(f))) << "max |f| = " << max_abs(f);
  s.set_state(x, v0, s.time(), 0);
  return max_abs(f);
}

/// The 2 x 2 x 1 box with its cortex at the top, grown tangentially (alpha0 = 0.4, H0 = 0.25)
/// under the law of `p`: forces = -dE/dx (tol 1e-7) at a perturbed state without a degenerate
/// element, and again with node 0 pushed past its cell's far corner (inverted elements).
/// Returns max |f| of the two states.
inline std::array<double, 2> expect_box_forces_are_energy_gradient_both_branches(SolverParams p) {
  auto m = make_box(2, 2, 1, 1.0, 1.0, 0.5);
  for (size_t i = 0; i < m.depth.size(); ++i) m.depth[i] = 0.5 - m.x0[3 * i + 2];  // cortex at the top
  p.growth.enabled = true;
  p.growth.alpha0 = 0.4;
  p.growth.alpha1 = 0.0;
  p.growth.H0 = 0.25;
  GrowthSolver s(m, p);
  const auto x = perturbed(m.x0, 0.08, 12);
  const double f_regular = expect_forces_are_energy_gradient(s, x, 1e-7);
  EXPECT_EQ(s.stats().degenerate, 0);
  auto xi = x;
  xi[0] += 0.75;
  xi[1] += 0.75;
  xi[2] += 0.75;  // node 0 past the cell's far corner: inverted
  s.set_state(xi, std::vector<real_t>(xi.size(), 0.0), 0, 0);
  EXPECT_GT(s.stats().inverted, 0);
  return {f_regular, expect_forces_are_energy_gradient(s, xi, 1e-7)};
}

/// x0 (#N x 3 row-major) rotated by 0.7 rad about (1, 2, -0.5) and translated by (0.3, -1.2, 2).
inline std::vector<real_t> rigidly_moved(const std::vector<real_t>& x0) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3(1, 2, -0.5).normalized()).toRotationMatrix();
  const Vec3 tr(0.3, -1.2, 2.0);
  std::vector<real_t> x(x0.size());
  for (size_t i = 0; i < x.size() / 3; ++i) {
    const Vec3 y = R * Vec3(x0[3 * i], x0[3 * i + 1], x0[3 * i + 2]) + tr;
    for (int d = 0; d < 3; ++d) x[3 * i + d] = y(d);
  }
  return x;
}

}  // namespace cf::test
