#include "host/analysis/spherical_map.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "host/core/error.hpp"

namespace cf::analysis {

MatX3r spherical_map(const Selection& sel) {
  if (!sel.ok()) throw NumericalError("no spherical map: the eigenfunction selection has status " + sel.status);
  const Eigen::Index nv = sel.aligned.rows();
  MatX3r S(nv, 3);
#pragma omp parallel for schedule(static)
  for (Eigen::Index i = 0; i < nv; ++i) {
    Eigen::Vector3d p;
    for (int d = 0; d < 3; ++d) p[d] = sel.sign[d] * sel.aligned(i, sel.index[d]);
    const double len = p.norm();
    if (len > 0) {
      S.row(i) = (p / len).transpose();
    } else {
      S.row(i).setZero();
    }
  }
  return S;
}

MapQuality map_quality(const MatX3r& S, const MatX3i& F, const Eigen::VectorXd& face_area) {
  MapQuality q;
  const Eigen::Index nf = F.rows();
  for (Eigen::Index i = 0; i < S.rows(); ++i)
    if (S.row(i).squaredNorm() == 0) ++q.zero_vertices;
  // Per-face solid angles in parallel, summed serially in face order (deterministic).
  Eigen::VectorXd omega(nf), det(nf);
#pragma omp parallel for schedule(static)
  for (Eigen::Index f = 0; f < nf; ++f) {
    const Eigen::Vector3d a = S.row(F(f, 0)), b = S.row(F(f, 1)), c = S.row(F(f, 2));
    det[f] = a.dot(b.cross(c));
    omega[f] = 2.0 * std::atan2(det[f], 1.0 + a.dot(b) + b.dot(c) + c.dot(a));
  }
  double omega_sum = 0, flipped_area = 0, amin = std::numeric_limits<double>::infinity(), amax = 0;
  index_t flipped = 0;
  for (Eigen::Index f = 0; f < nf; ++f) {
    omega_sum += omega[f];
    if (det[f] < 0) {
      ++flipped;
      flipped_area += face_area[f];
    }
    amin = std::min(amin, std::abs(omega[f]));
    amax = std::max(amax, std::abs(omega[f]));
  }
  q.flipped = flipped;
  const double total = face_area.sum();
  q.flipped_area_fraction = total > 0 ? flipped_area / total : 0.0;
  q.degree = omega_sum / (4.0 * std::numbers::pi);
  q.min_spherical_area = nf > 0 ? amin : 0.0;
  q.max_spherical_area = amax;
  q.bijective = q.flipped == 0 && q.zero_vertices == 0 && std::abs(q.degree - 1.0) < 1e-6;
  return q;
}

bool map_passes_gate(const MapQuality& q, const MapGate& gate) {
  return q.zero_vertices == 0 && std::abs(q.degree - 1.0) <= gate.degree_tolerance &&
         q.flipped_area_fraction <= gate.max_flipped_area_fraction &&
         (gate.max_flipped_area_fraction > 0 || q.flipped == 0);
}

}  // namespace cf::analysis
