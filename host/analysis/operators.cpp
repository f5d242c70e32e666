#include "host/analysis/operators.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <vector>

namespace cf::analysis {

Eigen::VectorXd triangle_areas(const SurfaceMesh& s) {
  const Eigen::Index nf = s.F.rows();
  Eigen::VectorXd A(nf);
#pragma omp parallel for schedule(static)
  for (Eigen::Index f = 0; f < nf; ++f) {
    const Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
    A[f] = 0.5 * (b - a).cross(c - a).norm();
  }
  return A;
}

SurfaceOperators assemble_operators(const SurfaceMesh& s, const OperatorOptions& opt) {
  SurfaceOperators op;
  const Eigen::Index nv = s.V.rows(), nf = s.F.rows();
  op.face_area = triangle_areas(s);
  const double mean_area = nf > 0 ? op.face_area.sum() / static_cast<double>(nf) : 0.0;
  const double amin = opt.area_clamp_rel * mean_area;

  using Trip = Eigen::Triplet<double>;
  // Pass 1 (parallel): per-triangle clamped area, corner cotangents and corner areas.
  // Per-corner contributions to ML and Amix are summed per vertex afterwards in triangle
  // order (deterministic).
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> cots(nf, 3), corner_mix(nf, 3);
  Eigen::VectorXd Aclamped(nf);
  index_t clamped = 0;

#pragma omp parallel for schedule(static) reduction(+ : clamped)
  for (Eigen::Index f = 0; f < nf; ++f) {
    Eigen::Vector3d x[3];
    for (int k = 0; k < 3; ++k) x[k] = s.V.row(s.F(f, k)).transpose();
    double A = op.face_area[f];
    if (!(A >= amin)) {
      A = amin;
      ++clamped;
    }
    Aclamped[f] = A;
    // Corner k: edge vectors to the other two corners; cot at k = (e1.e2) / (2A).
    double cot[3], l2[3];  // l2[k] = squared length of the edge opposite corner k
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e1 = x[(k + 1) % 3] - x[k], e2 = x[(k + 2) % 3] - x[k];
      cot[k] = e1.dot(e2) / (2.0 * A);
      l2[k] = (x[(k + 2) % 3] - x[(k + 1) % 3]).squaredNorm();
      cots(f, k) = cot[k];
    }
    // Meyer mixed area.
    const bool obtuse[3] = {cot[0] < 0, cot[1] < 0, cot[2] < 0};
    const bool any_obtuse = obtuse[0] || obtuse[1] || obtuse[2];
    for (int k = 0; k < 3; ++k) {
      if (!any_obtuse) {
        // Voronoi area at k: (|x_k - x_j|^2 cot(angle at i) + |x_k - x_i|^2 cot(angle at j)) / 8
        // where i, j are the other corners; |x_k - x_{k+1}|^2 = l2[k+2], opposite corner k+2.
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        corner_mix(f, k) = (l2[j] * cot[j] + l2[i] * cot[i]) / 8.0;
      } else {
        corner_mix(f, k) = obtuse[k] ? A / 2.0 : A / 4.0;
      }
    }
  }
  op.clamped_faces = clamped;

  // Pass 2: K, then M, each from 9 triplets per triangle at fixed slots (one triplet array
  // alive at a time keeps the peak memory at ~150 bytes per triangle).
  {
    std::vector<Trip> t(static_cast<size_t>(nf) * 9);
#pragma omp parallel for schedule(static)
    for (Eigen::Index f = 0; f < nf; ++f) {
      const int idx[3] = {s.F(f, 0), s.F(f, 1), s.F(f, 2)};
      size_t slot = static_cast<size_t>(f) * 9;
      double diag[3] = {0, 0, 0};
      for (int k = 0; k < 3; ++k) {
        // Edge opposite corner k joins i = k+1 and j = k+2: K_ij += -cot_k / 2.
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        const double w = -0.5 * cots(f, k);
        t[slot++] = Trip(idx[i], idx[j], w);
        t[slot++] = Trip(idx[j], idx[i], w);
        diag[i] -= w;
        diag[j] -= w;
      }
      for (int k = 0; k < 3; ++k) t[slot++] = Trip(idx[k], idx[k], diag[k]);
    }
    op.K.resize(nv, nv);
    op.K.setFromTriplets(t.begin(), t.end());
  }
  {
    std::vector<Trip> t(static_cast<size_t>(nf) * 9);
#pragma omp parallel for schedule(static)
    for (Eigen::Index f = 0; f < nf; ++f) {
      const int idx[3] = {s.F(f, 0), s.F(f, 1), s.F(f, 2)};
      const double A = Aclamped[f];
      size_t slot = static_cast<size_t>(f) * 9;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) t[slot++] = Trip(idx[a], idx[b], a == b ? A / 6.0 : A / 12.0);
    }
    op.M.resize(nv, nv);
    op.M.setFromTriplets(t.begin(), t.end());
  }
  op.ML = Eigen::VectorXd::Zero(nv);
  op.area_mixed = Eigen::VectorXd::Zero(nv);
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      op.ML[s.F(f, k)] += Aclamped[f] / 3.0;
      op.area_mixed[s.F(f, k)] += corner_mix(f, k);
    }
  op.total_area = op.ML.sum();
  return op;
}

SparseMatrix diagonal_matrix(const Eigen::VectorXd& d) {
  SparseMatrix D(d.size(), d.size());
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<size_t>(d.size()));
  for (Eigen::Index i = 0; i < d.size(); ++i) t.emplace_back(i, i, d[i]);
  D.setFromTriplets(t.begin(), t.end());
  return D;
}

}  // namespace cf::analysis
