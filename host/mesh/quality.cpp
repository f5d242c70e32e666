// Tet-mesh quality measures and the reference mesh-spacing estimate (see quality.hpp).
// Hand-rolled on purpose: the formulas are a few lines of Eigen each, and pulling gmsh (which
// has qmTetrahedron) into the mesh library would make every component depend on it.
#include "host/mesh/quality.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

namespace cf {
namespace {

// Face k of a tet is the one opposite corner k, ordered so that its right-hand normal points
// away from corner k when the tet is positive (same table as surface.cpp).
constexpr int kFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
// Edge e = (i, j) is shared by the faces opposite its two other corners (k, l).
constexpr int kEdgeFaces[6][2] = {{2, 3}, {1, 3}, {1, 2}, {0, 3}, {0, 2}, {0, 1}};
constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

template <size_t N>
size_t clamped_bin(real_t value, real_t bin_width) {
  if (!(value > 0)) return 0;  // also NaN
  const auto k = static_cast<size_t>(value / bin_width);
  return std::min(k, N - 1);
}

}  // namespace

TetQuality tet_quality(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                       const Eigen::Vector3d& d) {
  const Eigen::Vector3d p[4] = {a, b, c, d};
  const Eigen::Vector3d u = b - a, v = c - a, w = d - a;
  const real_t six_v = u.dot(v.cross(w));  // 6 V, signed

  TetQuality q;
  real_t edge_sum = 0;
  for (const auto& e : kEdges) edge_sum += (p[e[1]] - p[e[0]]).norm();
  q.mean_edge = edge_sum / 6.0;

  // Area vectors (2 x area, outward for a positive tet).
  Eigen::Vector3d n[4];
  real_t area_sum = 0, area_max = 0;
  bool degenerate_face = false;
  for (int k = 0; k < 4; ++k) {
    n[k] = (p[kFaces[k][1]] - p[kFaces[k][0]]).cross(p[kFaces[k][2]] - p[kFaces[k][0]]);
    const real_t area = 0.5 * n[k].norm();
    area_sum += area;
    area_max = std::max(area_max, area);
    if (!(area > 0)) degenerate_face = true;
  }

  // Interior dihedral at an edge = pi - angle between the two faces' outward normals.
  if (degenerate_face || six_v == 0) {
    q.min_dihedral_deg = 0;
  } else {
    real_t min_angle = std::numeric_limits<real_t>::infinity();
    for (const auto& f : kEdgeFaces) {
      const Eigen::Vector3d& n1 = n[f[0]];
      const Eigen::Vector3d& n2 = n[f[1]];
      const real_t between = std::atan2(n1.cross(n2).norm(), n1.dot(n2));
      min_angle = std::min(min_angle, std::numbers::pi - between);
    }
    q.min_dihedral_deg = min_angle * 180.0 / std::numbers::pi;
  }

  if (six_v == 0 || !(area_sum > 0)) {
    q.radius_ratio = 0;
    q.min_altitude = 0;
    return q;
  }
  const real_t vol = six_v / 6.0;
  const real_t abs_v = std::abs(vol);
  const Eigen::Vector3d circ =
      u.squaredNorm() * v.cross(w) + v.squaredNorm() * w.cross(u) + w.squaredNorm() * u.cross(v);
  const real_t r_circ = circ.norm() / (12.0 * abs_v);
  const real_t r_in = 3.0 * abs_v / area_sum;
  q.radius_ratio = (vol > 0 ? 1.0 : -1.0) * 3.0 * r_in / r_circ;
  q.min_altitude = 3.0 * vol / area_max;
  return q;
}

std::vector<TetQuality> tet_quality_for_tets(const TetMesh& mesh) {
  const index_t nt = mesh.num_tets();
  std::vector<TetQuality> out(static_cast<size_t>(nt));
#pragma omp parallel for schedule(static)
  for (index_t e = 0; e < nt; ++e) {
    const auto x = [&](int k) -> Eigen::Vector3d { return mesh.nodes.row(mesh.tets(e, k)).transpose(); };
    out[static_cast<size_t>(e)] = tet_quality(x(0), x(1), x(2), x(3));
  }
  return out;
}

MeshQuality compute_mesh_quality(const TetMesh& mesh) {
  MeshQuality s;
  const std::vector<TetQuality> q = tet_quality_for_tets(mesh);
  if (q.empty()) return s;
  // Serial reduction in tet order: bitwise identical for every thread count.
  constexpr real_t inf = std::numeric_limits<real_t>::infinity();
  s.num_tets = static_cast<index_t>(q.size());
  s.min_dihedral_deg = inf;
  s.min_radius_ratio = inf;
  s.min_altitude = inf;
  s.min_edge = inf;
  s.max_min_dihedral_deg = -inf;
  s.max_radius_ratio = -inf;
  s.max_altitude = -inf;
  s.max_edge = -inf;
  real_t sum_dih = 0, sum_rr = 0, sum_alt = 0, sum_edge = 0;
  for (size_t e = 0; e < q.size(); ++e) {
    const TetQuality& t = q[e];
    const auto id = static_cast<index_t>(e);
    if (t.min_dihedral_deg < s.min_dihedral_deg) {
      s.min_dihedral_deg = t.min_dihedral_deg;
      s.min_dihedral_tet = id;
    }
    if (t.radius_ratio < s.min_radius_ratio) {
      s.min_radius_ratio = t.radius_ratio;
      s.worst_tet = id;
    }
    if (t.min_altitude < s.min_altitude) {
      s.min_altitude = t.min_altitude;
      s.min_altitude_tet = id;
    }
    s.min_edge = std::min(s.min_edge, t.mean_edge);
    s.max_min_dihedral_deg = std::max(s.max_min_dihedral_deg, t.min_dihedral_deg);
    s.max_radius_ratio = std::max(s.max_radius_ratio, t.radius_ratio);
    s.max_altitude = std::max(s.max_altitude, t.min_altitude);
    s.max_edge = std::max(s.max_edge, t.mean_edge);
    sum_dih += t.min_dihedral_deg;
    sum_rr += t.radius_ratio;
    sum_alt += t.min_altitude;
    sum_edge += t.mean_edge;
    if (!(t.min_altitude > 0)) ++s.num_inverted;
    ++s.radius_ratio_hist[clamped_bin<10>(t.radius_ratio, 0.1)];
    ++s.dihedral_hist[clamped_bin<9>(t.min_dihedral_deg, 10.0)];
  }
  const auto n = static_cast<real_t>(q.size());
  s.mean_dihedral_deg = sum_dih / n;
  s.mean_radius_ratio = sum_rr / n;
  s.mean_altitude = sum_alt / n;
  s.mean_edge = sum_edge / n;
  return s;
}

namespace {
// Lengths of the undirected edges of a surface, each once, in (min id, max id) order.
std::vector<real_t> undirected_edge_lengths(const SurfaceMesh& s) {
  std::vector<std::pair<index_t, index_t>> edges;
  edges.reserve(static_cast<size_t>(s.num_faces()) * 3);
  for (index_t f = 0; f < s.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const index_t i = s.F(f, k), j = s.F(f, (k + 1) % 3);
      edges.emplace_back(std::min(i, j), std::max(i, j));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<real_t> len;
  len.reserve(edges.size());
  for (const auto& [i, j] : edges) len.push_back((s.V.row(i) - s.V.row(j)).norm());
  return len;
}
}  // namespace

real_t mean_edge_length(const SurfaceMesh& surface) {
  const std::vector<real_t> len = undirected_edge_lengths(surface);
  if (len.empty()) return 0;
  real_t sum = 0;
  for (real_t l : len) sum += l;
  return sum / static_cast<real_t>(len.size());
}

real_t estimate_spacing(const SurfaceMesh& surface) {
  const std::vector<real_t> len = undirected_edge_lengths(surface);
  if (len.empty()) return 0;
  real_t sum = 0, mn = std::numeric_limits<real_t>::infinity();
  for (real_t l : len) {
    sum += l;
    mn = std::min(mn, l);
  }
  return 0.5 * (sum / static_cast<real_t>(len.size()) + mn);
}

real_t estimate_spacing(const TetMesh& mesh) { return estimate_spacing(extract_surface(mesh).surface); }

}  // namespace cf
