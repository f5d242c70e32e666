// Loop subdivision, Taubin smoothing and bend angles (see surface_prep.hpp).
#include "host/mesh/surface_prep.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <unordered_map>
#include <vector>

#include "host/core/error.hpp"

namespace cf {
namespace {

void require_closed(const SurfaceMesh& s, const char* what) {
  const std::string src = s.source.empty() ? std::string("<surface>") : s.source;
  if (s.num_vertices() < 4 || s.num_faces() < 4)
    throw_data_error("empty", src, 0,
                     fmt::format("{} needs a closed surface of at least 4 vertices and 4 triangles (got {} and {})",
                                 what, s.num_vertices(), s.num_faces()));
  if (const std::string bad = check_closed_oriented_manifold(s); !bad.empty())
    throw_data_error("not-closed", src, 0,
                     fmt::format("{}: {}; it needs a closed, consistently oriented surface", what, bad));
}

std::uint64_t edge_key(index_t a, index_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

// Undirected edges of a closed surface: endpoints (a < b) and, for each, the vertex opposite it
// in each of its two triangles and those triangles.
struct EdgeTable {
  std::vector<std::array<index_t, 2>> ends, opposite, faces;
  std::unordered_map<std::uint64_t, index_t> index;
};

EdgeTable build_edges(const SurfaceMesh& s) {
  EdgeTable t;
  t.index.reserve(static_cast<size_t>(s.num_faces()) * 2);
  for (index_t f = 0; f < s.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const index_t a = s.F(f, k), b = s.F(f, (k + 1) % 3), c = s.F(f, (k + 2) % 3);
      const auto [it, fresh] = t.index.try_emplace(edge_key(a, b), static_cast<index_t>(t.ends.size()));
      if (fresh) {
        t.ends.push_back({std::min(a, b), std::max(a, b)});
        t.opposite.push_back({c, kInvalidIndex});
        t.faces.push_back({f, kInvalidIndex});
      } else {
        t.opposite[static_cast<size_t>(it->second)][1] = c;
        t.faces[static_cast<size_t>(it->second)][1] = f;
      }
    }
  return t;
}

// Vertex neighbours in CSR form (offsets #V+1, list) from the edges.
void neighbours(index_t nv, const EdgeTable& e, std::vector<index_t>& off, std::vector<index_t>& nb) {
  off.assign(static_cast<size_t>(nv) + 1, 0);
  for (const auto& ab : e.ends) {
    ++off[static_cast<size_t>(ab[0]) + 1];
    ++off[static_cast<size_t>(ab[1]) + 1];
  }
  for (size_t i = 0; i < static_cast<size_t>(nv); ++i) off[i + 1] += off[i];
  nb.assign(static_cast<size_t>(off.back()), 0);
  std::vector<index_t> fill(off.begin(), off.end() - 1);
  for (const auto& ab : e.ends) {
    nb[static_cast<size_t>(fill[static_cast<size_t>(ab[0])]++)] = ab[1];
    nb[static_cast<size_t>(fill[static_cast<size_t>(ab[1])]++)] = ab[0];
  }
}

SurfaceMesh loop_once(const SurfaceMesh& s) {
  const EdgeTable e = build_edges(s);
  const index_t nv = s.num_vertices();
  const double total = static_cast<double>(nv) + static_cast<double>(e.ends.size());
  if (total > static_cast<double>(std::numeric_limits<index_t>::max()))
    throw UsageError(
        fmt::format("--subdivide: the subdivided surface would have {:.3g} vertices, more than 32-bit "
                    "indices hold; use fewer levels",
                    total));
  std::vector<index_t> off, nb;
  neighbours(nv, e, off, nb);
  SurfaceMesh out;
  out.source = s.source;
  out.V.resize(nv + static_cast<index_t>(e.ends.size()), 3);
  for (index_t v = 0; v < nv; ++v) {
    const index_t n = off[static_cast<size_t>(v) + 1] - off[static_cast<size_t>(v)];
    const double c = 3.0 / 8.0 + 0.25 * std::cos(2 * std::numbers::pi / n);
    const double beta = (5.0 / 8.0 - c * c) / n;
    Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
    for (index_t j = off[static_cast<size_t>(v)]; j < off[static_cast<size_t>(v) + 1]; ++j)
      sum += s.V.row(nb[static_cast<size_t>(j)]);
    out.V.row(v) = (1 - n * beta) * s.V.row(v) + beta * sum;
  }
  for (size_t i = 0; i < e.ends.size(); ++i) {
    const auto& ab = e.ends[i];
    const auto& cd = e.opposite[i];
    out.V.row(nv + static_cast<index_t>(i)) =
        3.0 / 8.0 * (s.V.row(ab[0]) + s.V.row(ab[1])) + 1.0 / 8.0 * (s.V.row(cd[0]) + s.V.row(cd[1]));
  }
  out.F.resize(4 * s.num_faces(), 3);
  for (index_t f = 0; f < s.num_faces(); ++f) {
    const index_t a = s.F(f, 0), b = s.F(f, 1), c = s.F(f, 2);
    const index_t ab = nv + e.index.at(edge_key(a, b)), bc = nv + e.index.at(edge_key(b, c)),
                  ca = nv + e.index.at(edge_key(c, a));
    out.F.row(4 * f) << a, ab, ca;
    out.F.row(4 * f + 1) << ab, b, bc;
    out.F.row(4 * f + 2) << ca, bc, c;
    out.F.row(4 * f + 3) << ab, bc, ca;
  }
  return out;
}

}  // namespace

SurfaceMesh loop_subdivide(const SurfaceMesh& s, int levels) {
  if (levels < 0) throw UsageError(fmt::format("--subdivide: levels must be >= 0 (got {})", levels));
  require_closed(s, "Loop subdivision");
  SurfaceMesh out = s;
  for (int i = 0; i < levels; ++i) out = loop_once(out);
  return out;
}

SurfaceMesh taubin_smooth(const SurfaceMesh& s, int iterations, double lambda, double mu) {
  if (iterations < 0) throw UsageError(fmt::format("--smooth-taubin: iterations must be >= 0 (got {})", iterations));
  if (!(lambda > 0 && lambda < 1 && mu < -lambda && mu > -1))
    throw UsageError(fmt::format("Taubin smoothing needs 0 < lambda < -mu < 1 (got lambda {}, mu {})", lambda, mu));
  require_closed(s, "Taubin smoothing");
  const EdgeTable e = build_edges(s);
  std::vector<index_t> off, nb;
  neighbours(s.num_vertices(), e, off, nb);
  SurfaceMesh out = s;
  MatX3r next(s.num_vertices(), 3);
  const auto step = [&](double w) {
    for (index_t v = 0; v < out.num_vertices(); ++v) {
      Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
      const index_t b = off[static_cast<size_t>(v)], en = off[static_cast<size_t>(v) + 1];
      for (index_t j = b; j < en; ++j) mean += out.V.row(nb[static_cast<size_t>(j)]);
      mean /= static_cast<double>(en - b);
      next.row(v) = out.V.row(v) + w * (mean - out.V.row(v));
    }
    out.V.swap(next);
  };
  for (int i = 0; i < iterations; ++i) {
    step(lambda);
    step(mu);
  }
  return out;
}

BendAngleStats bend_angles(const SurfaceMesh& s) {
  require_closed(s, "bend angles");
  const EdgeTable e = build_edges(s);
  const auto normal = [&](index_t f) -> Eigen::Vector3d {
    const Eigen::Vector3d a = s.V.row(s.F(f, 0)).transpose(), b = s.V.row(s.F(f, 1)).transpose(),
                          c = s.V.row(s.F(f, 2)).transpose();
    return (b - a).cross(c - a);
  };
  std::vector<double> ang;
  ang.reserve(e.faces.size());
  for (const auto& f : e.faces) {
    const Eigen::Vector3d n0 = normal(f[0]), n1 = normal(f[1]);
    const double l = n0.norm() * n1.norm();
    if (!(l > 0)) continue;
    ang.push_back(std::acos(std::clamp(n0.dot(n1) / l, -1.0, 1.0)) * 180 / std::numbers::pi);
  }
  BendAngleStats st;
  st.edges = static_cast<index_t>(ang.size());
  if (ang.empty()) return st;
  double sum = 0;
  for (double a : ang) sum += a;
  st.mean_deg = sum / static_cast<double>(ang.size());
  std::sort(ang.begin(), ang.end());
  st.max_deg = ang.back();
  st.p99_deg = ang[static_cast<size_t>(0.99 * static_cast<double>(ang.size() - 1))];
  return st;
}

Eigen::Vector3d enclosed_centroid(const SurfaceMesh& s) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double vol = 0;
  for (index_t f = 0; f < s.num_faces(); ++f) {
    const Eigen::Vector3d a = s.V.row(s.F(f, 0)).transpose(), b = s.V.row(s.F(f, 1)).transpose(),
                          d = s.V.row(s.F(f, 2)).transpose();
    const double v = a.dot(b.cross(d)) / 6;
    vol += v;
    c += v * (a + b + d) / 4;
  }
  if (!(vol > 0))
    throw_data_error(
        "inward-oriented", s.source.empty() ? std::string("<surface>") : s.source, 0,
        fmt::format("the surface encloses a volume {:g} <= 0; it must be closed and oriented outward", vol));
  return c / vol;
}

double predicted_normalization_scale(const SurfaceMesh& s) {
  const Eigen::Vector3d c = enclosed_centroid(s);
  double m = 0;
  for (index_t v = 0; v < s.num_vertices(); ++v)
    for (int k = 0; k < 3; ++k) m = std::max(m, std::abs(s.V(v, k) - c[k]));
  return m;
}

}  // namespace cf
