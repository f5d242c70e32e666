#include "host/analysis/textures.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace cf::analysis {

MatX3r vertex_normals_area_weighted(const SurfaceMesh& s) {
  const Eigen::Index nv = s.V.rows(), nf = s.F.rows();
  MatX3r N = MatX3r::Zero(nv, 3);
  // Serial scatter in face order (deterministic); the face cross product has length 2A, so
  // summing it is the area weighting.
  for (Eigen::Index f = 0; f < nf; ++f) {
    const Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
    const Eigen::RowVector3d n = (b - a).cross(c - a).transpose();
    for (int k = 0; k < 3; ++k) N.row(s.F(f, k)) += n;
  }
#pragma omp parallel for schedule(static)
  for (Eigen::Index v = 0; v < nv; ++v) {
    const double len = N.row(v).norm();
    if (len > 0) N.row(v) /= len;
  }
  return N;
}

Eigen::VectorXd normal_edge_angle(const SurfaceMesh& s, const VertexAdjacency& adj, const MatX3r& N) {
  const Eigen::Index nv = s.V.rows();
  Eigen::VectorXd a = Eigen::VectorXd::Zero(nv);
#pragma omp parallel for schedule(static)
  for (Eigen::Index i = 0; i < nv; ++i) {
    const Eigen::Vector3d xi = s.V.row(i), ni = N.row(i);
    double sum = 0;
    const index_t b = adj.offset[i], e = adj.offset[i + 1];
    for (index_t k = b; k < e; ++k) {
      const Eigen::Vector3d d = xi - s.V.row(adj.nbr[k]).transpose();
      const double len = d.norm();
      if (len > 0) sum += std::asin(std::clamp(ni.dot(d) / len, -1.0, 1.0));
    }
    a[i] = e > b ? sum / (e - b) : 0.0;
  }
  return a;
}

Eigen::VectorXd normal_edge_angle_curvature(const SurfaceMesh& s, const VertexAdjacency& adj,
                                            const Eigen::VectorXd& a) {
  const Eigen::Index nv = s.V.rows();
  Eigen::VectorXd k(nv);
#pragma omp parallel for schedule(static)
  for (Eigen::Index i = 0; i < nv; ++i) {
    double hsum = 0;
    const index_t b = adj.offset[i], e = adj.offset[i + 1];
    for (index_t j = b; j < e; ++j) hsum += (s.V.row(i) - s.V.row(adj.nbr[j])).norm();
    const double hbar = e > b ? hsum / (e - b) : 0.0;
    k[i] = hbar > 0 ? 2.0 * std::sin(a[i]) / hbar : 0.0;
  }
  return k;
}

Eigen::VectorXd mean_curvature_cotangent(const SurfaceMesh& s, const SurfaceOperators& op, const MatX3r& N) {
  const Eigen::Index nv = s.V.rows();
  const Eigen::MatrixXd V = s.V;  // column-major copy for the sparse product
  const Eigen::MatrixXd h = op.K * V;
  Eigen::VectorXd H(nv);
#pragma omp parallel for schedule(static)
  for (Eigen::Index i = 0; i < nv; ++i) {
    const double len = h.row(i).norm();
    const double sgn = h.row(i).dot(N.row(i)) >= 0 ? 1.0 : -1.0;
    H[i] = op.area_mixed[i] > 0 ? sgn * len / (2.0 * op.area_mixed[i]) : 0.0;
  }
  return H;
}

}  // namespace cf::analysis
