#include "host/analysis/resample.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "host/analysis/topology.hpp"
#include "host/core/error.hpp"
#include "host/mesh/row_kdtree.hpp"

namespace cf::analysis {

// SphereResampler::Impl (declared in the header) holds the tree, so its type has to have
// linkage: cf::RowKdTree, not a type of an anonymous namespace (GCC's -Wsubobject-linkage in
// the unity build of the ASan preset).
using KdTree = RowKdTree<std::uint32_t>;

struct SphereResampler::Impl {
  const MatX3r& S;
  const MatX3i& F;
  ResampleOptions opt;
  MatX3r centroid;
  RowCloud cloud;
  std::unique_ptr<KdTree> tree;
  MatX3i adj;

  Impl(const MatX3r& s, const MatX3i& f, const ResampleOptions& o) : S(s), F(f), opt(o) {}

  // Barycentric weights of the central projection of q onto triangle t; returns the sum
  // alpha + beta + gamma (<= 0: q is on the far side) and writes normalised weights.
  // alpha = det(q,b,c), beta = det(a,q,c), gamma = det(a,b,q) are linear in q; they are
  // evaluated as D(p) + D(q - p) with p the corner nearest q, where D(p) is exactly
  // (det(a,b,c), 0, 0) for p = a (and so on). The rounding error then scales with |q - p|
  // instead of |q|, so a query at (or next to) a vertex of a tiny spherical triangle gets
  // weights exact to ~1e-16 relative instead of ~1e-16 / det.
  double weights(Eigen::Index t, const Eigen::Vector3d& q, Eigen::Vector3d& w) const {
    const Eigen::Vector3d x[3] = {S.row(F(t, 0)).transpose(), S.row(F(t, 1)).transpose(), S.row(F(t, 2)).transpose()};
    const double det = x[0].dot(x[1].cross(x[2]));
    if (det == 0 || !std::isfinite(det)) {
      w.setConstant(-std::numeric_limits<double>::infinity());
      return 0;
    }
    int p = 0;
    double dmin = (q - x[0]).squaredNorm();
    for (int k = 1; k < 3; ++k) {
      const double dk = (q - x[k]).squaredNorm();
      if (dk < dmin) {
        dmin = dk;
        p = k;
      }
    }
    const Eigen::Vector3d d = q - x[p];
    // det with d in slot k: slot 0 -> d.(x1 x x2), slot 1 -> x0.(d x x2), slot 2 -> x0.(x1 x d)
    w << d.dot(x[1].cross(x[2])), x[0].dot(d.cross(x[2])), x[0].dot(x[1].cross(d));
    w[p] += det;
    w /= det;
    const double sum = w.sum();
    if (sum > 0) w /= sum;
    return sum;
  }
};

SphereResampler::SphereResampler(const MatX3r& S, const MatX3i& F, const ResampleOptions& opt)
    : impl_(std::make_unique<Impl>(S, F, opt)) {
  if (F.rows() == 0) throw UsageError("cannot resample from a surface with no triangles");
  if (opt.k < 1) throw UsageError("resampling needs k >= 1 nearest triangles");
  const Eigen::Index nf = F.rows();
  impl_->centroid.resize(nf, 3);
#pragma omp parallel for schedule(static)
  for (Eigen::Index t = 0; t < nf; ++t) {
    const Eigen::RowVector3d c = S.row(F(t, 0)) + S.row(F(t, 1)) + S.row(F(t, 2));
    const double len = c.norm();
    impl_->centroid.row(t) = len > 0 ? Eigen::RowVector3d(c / len) : c;
  }
  impl_->cloud.rows = &impl_->centroid;
  impl_->tree = std::make_unique<KdTree>(3, impl_->cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  impl_->adj = face_adjacency(F);
}

SphereResampler::~SphereResampler() = default;

Eigen::MatrixXd SphereResampler::resample(const Eigen::MatrixXd& values, const MatX3r& Q, ResampleStats* stats) const {
  const Impl& im = *impl_;
  if (values.rows() != im.S.rows())
    throw UsageError("resample: " + std::to_string(values.rows()) + " values for " + std::to_string(im.S.rows()) +
                     " source vertices");
  const Eigen::Index nq = Q.rows(), m = values.cols();
  Eigen::MatrixXd out(nq, m);
  const int k = static_cast<int>(std::min<Eigen::Index>(im.opt.k, im.F.rows()));
  const double tol = -im.opt.weight_tol;
  index_t n_direct = 0, n_walk = 0, n_clamp = 0;

#pragma omp parallel for schedule(dynamic, 256) reduction(+ : n_direct, n_walk, n_clamp)
  for (Eigen::Index i = 0; i < nq; ++i) {
    Eigen::Vector3d q = Q.row(i).transpose();
    const double ql = q.norm();
    if (ql > 0) q /= ql;
    std::uint32_t idx[32];
    double d2[32];
    const int kk = std::min(k, 32);
    const size_t found = im.tree->knnSearch(q.data(), static_cast<size_t>(kk), idx, d2);
    Eigen::Index tri = -1, best_t = -1;
    Eigen::Vector3d w, best_w = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
    for (size_t j = 0; j < found; ++j) {
      const double sum = im.weights(idx[j], q, w);
      if (sum > 0 && w.minCoeff() >= tol) {
        tri = idx[j];
        break;
      }
      if (sum > 0 && w.minCoeff() > best_w.minCoeff()) {
        best_w = w;
        best_t = idx[j];
      }
    }
    if (tri >= 0) {
      ++n_direct;
    } else {
      // Walk from the best candidate (or the nearest) across the most violated edge.
      Eigen::Index t = best_t >= 0 ? best_t : static_cast<Eigen::Index>(idx[0]);
      for (int step = 0; step < im.opt.max_walk && tri < 0; ++step) {
        const double sum = im.weights(t, q, w);
        if (sum > 0 && w.minCoeff() >= tol) {
          tri = t;
          break;
        }
        if (sum > 0 && w.minCoeff() > best_w.minCoeff()) {
          best_w = w;
          best_t = t;
        }
        Eigen::Index c;
        w.minCoeff(&c);
        const index_t nb = im.adj(t, c);
        if (nb < 0) break;
        t = nb;
      }
      if (tri >= 0) {
        ++n_walk;
      } else {
        ++n_clamp;
        tri = best_t >= 0 ? best_t : static_cast<Eigen::Index>(idx[0]);
        w = best_t >= 0 ? best_w : Eigen::Vector3d::Constant(1.0 / 3.0);
        w = w.cwiseMax(0.0);
        const double sw = w.sum();
        w = sw > 0 ? Eigen::Vector3d(w / sw) : Eigen::Vector3d::Constant(1.0 / 3.0);
        out.row(i) =
            w[0] * values.row(im.F(tri, 0)) + w[1] * values.row(im.F(tri, 1)) + w[2] * values.row(im.F(tri, 2));
        continue;
      }
    }
    im.weights(tri, q, w);
    out.row(i) = w[0] * values.row(im.F(tri, 0)) + w[1] * values.row(im.F(tri, 1)) + w[2] * values.row(im.F(tri, 2));
  }
  if (stats) {
    stats->queries = static_cast<index_t>(nq);
    stats->direct = n_direct;
    stats->walked = n_walk;
    stats->clamped = n_clamp;
  }
  return out;
}

Eigen::VectorXd resample_on_sphere(const MatX3r& S_src, const MatX3i& F_src, const Eigen::VectorXd& values,
                                   const MatX3r& Q, ResampleStats* stats, const ResampleOptions& opt) {
  SphereResampler r(S_src, F_src, opt);
  Eigen::MatrixXd v = values;
  return r.resample(v, Q, stats).col(0);
}

}  // namespace cf::analysis
