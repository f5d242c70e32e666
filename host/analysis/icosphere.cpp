#include "host/analysis/icosphere.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "host/core/error.hpp"

namespace cf::analysis {

SurfaceMesh make_icosphere(int levels, real_t radius) {
  if (levels < 0 || levels > 9)
    throw UsageError("icosphere subdivision level " + std::to_string(levels) +
                     " is outside 0..9 (level 9 already has 2.6 million vertices)");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> P = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : P) p.normalize();
  std::vector<Eigen::Vector3i> T = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                                    {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::unordered_map<std::uint64_t, int> mid;
    mid.reserve(T.size() * 2);
    auto midpoint = [&](int a, int b) {
      const std::uint64_t key =
          (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint32_t>(std::max(a, b));
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      P.push_back((P[a] + P[b]).normalized());
      const int id = static_cast<int>(P.size()) - 1;
      mid.emplace(key, id);
      return id;
    };
    std::vector<Eigen::Vector3i> T2;
    T2.reserve(T.size() * 4);
    for (const auto& f : T) {
      const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      T2.push_back({f[0], a, c});
      T2.push_back({f[1], b, a});
      T2.push_back({f[2], c, b});
      T2.push_back({a, b, c});
    }
    T.swap(T2);
  }
  SurfaceMesh s;
  s.V.resize(static_cast<Eigen::Index>(P.size()), 3);
  for (size_t i = 0; i < P.size(); ++i) s.V.row(static_cast<Eigen::Index>(i)) = radius * P[i].transpose();
  s.F.resize(static_cast<Eigen::Index>(T.size()), 3);
  for (size_t f = 0; f < T.size(); ++f) {
    Eigen::Vector3i tri = T[f];
    // Orient outward: the face normal must point away from the centre.
    const Eigen::Vector3d n = (P[tri[1]] - P[tri[0]]).cross(P[tri[2]] - P[tri[0]]);
    if (n.dot(P[tri[0]] + P[tri[1]] + P[tri[2]]) < 0) std::swap(tri[1], tri[2]);
    s.F.row(static_cast<Eigen::Index>(f)) = tri.transpose();
  }
  s.source = "icosphere(levels=" + std::to_string(levels) + ", r=" + std::to_string(radius) + ")";
  return s;
}

SurfaceMesh make_ellipsoid(int levels, real_t a, real_t b, real_t c) {
  SurfaceMesh s = make_icosphere(levels, 1.0);
  s.V.col(0) *= a;
  s.V.col(1) *= b;
  s.V.col(2) *= c;
  s.source = "ellipsoid(levels=" + std::to_string(levels) + ", " + std::to_string(a) + ":" + std::to_string(b) + ":" +
             std::to_string(c) + ")";
  return s;
}

std::vector<real_t> ellipsoid_mean_curvature(const MatX3r& P, real_t a, real_t b, real_t c) {
  const Eigen::Vector3d h(2 / (a * a), 2 / (b * b), 2 / (c * c));  // diagonal Hessian of f
  std::vector<real_t> H(static_cast<size_t>(P.rows()));
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const Eigen::Vector3d g = h.cwiseProduct(P.row(i).transpose());  // grad f
    const double g2 = g.squaredNorm(), gn = std::sqrt(g2);
    // div(g/|g|) = (tr(Hess) |g|^2 - g^T Hess g) / |g|^3
    const double div = (h.sum() * g2 - g.dot(h.cwiseProduct(g))) / (g2 * gn);
    H[static_cast<size_t>(i)] = 0.5 * div;
  }
  return H;
}

SurfaceMesh make_brainlike_surface(int levels, real_t amp, real_t freq) {
  SurfaceMesh s = make_icosphere(levels, 1.0);
  const Eigen::Vector3d axes(1.0, 0.85, 0.7);
  for (Eigen::Index i = 0; i < s.V.rows(); ++i) {
    const Eigen::Vector3d d = s.V.row(i).transpose();
    const double r = 1.0 + 0.12 * d.x() * d.y() + 0.08 * (d.z() * d.z() - 1.0 / 3.0) +
                     amp * std::sin(freq * d.x()) * std::sin(freq * d.y()) * std::sin(freq * d.z());
    s.V.row(i) = (r * d).cwiseProduct(axes).transpose();
  }
  s.source = "brainlike(levels=" + std::to_string(levels) + ")";
  return s;
}

}  // namespace cf::analysis
