#include "host/analysis/selection.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "host/analysis/correlation.hpp"
#include "host/core/error.hpp"

namespace cf::analysis {

namespace {

// Rotates the columns c0..c1 of U (a near-degenerate cluster) so that they align with the
// coordinate axes most present in the cluster: B = U_c^T M Xhat (c x 3); the t = min(c, 3)
// axes with the largest column norms of B are the targets; with the full SVD of
// B_t = P S Q^T, R = P blockdiag(Q^T, I_{c-t}); column j of U_c R then has the largest
// M-inner product with axis sel[j] (orthogonal Procrustes).
void align_cluster(Eigen::MatrixXd& U, int c0, int c1, const SparseMatrix& M, const Eigen::MatrixXd& Xhat) {
  const int c = c1 - c0 + 1;
  const Eigen::MatrixXd Uc = U.middleCols(c0, c);
  const Eigen::MatrixXd B = Uc.transpose() * (M * Xhat);  // c x 3
  std::array<int, 3> axes = {0, 1, 2};
  std::stable_sort(axes.begin(), axes.end(), [&](int a, int b) { return B.col(a).norm() > B.col(b).norm(); });
  const int t = std::min(c, 3);
  Eigen::MatrixXd Bt(c, t);
  for (int j = 0; j < t; ++j) Bt.col(j) = B.col(axes[j]);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Bt, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::MatrixXd G = Eigen::MatrixXd::Identity(c, c);
  G.topLeftCorner(t, t) = svd.matrixV().transpose();
  const Eigen::MatrixXd R = svd.matrixU() * G;
  U.middleCols(c0, c) = Uc * R;
}

}  // namespace

Selection select_eigenfunctions(const EigenResult& eig, const SparseMatrix& M, const MatX3r& V,
                                const VertexAdjacency& adj, const SelectionOptions& opt) {
  const int m = static_cast<int>(eig.vectors.cols());
  if (opt.first < 1 || opt.last < opt.first + 2 || opt.last >= m)
    throw UsageError(
        "eigenfunction selection needs 1 <= first, first + 2 <= last < number of "
        "eigenpairs (" +
        std::to_string(m) + "); got " + std::to_string(opt.first) + ".." + std::to_string(opt.last));
  const Eigen::Index nv = eig.vectors.rows();
  Selection sel;
  Eigen::MatrixXd U = eig.vectors;

  // Xhat: M-centred coordinates, unit M-norm columns.
  Eigen::MatrixXd X = V;
  const Eigen::VectorXd m1 = M * Eigen::VectorXd::Ones(nv);
  const double W = m1.sum();
  for (int d = 0; d < 3; ++d) {
    X.col(d).array() -= m1.dot(X.col(d)) / W;
    const double nrm = std::sqrt(X.col(d).dot(M * X.col(d)));
    if (nrm > 0) X.col(d) /= nrm;
  }

  // Clusters among 1..m-1 that reach into first..last.
  const Eigen::VectorXd& lam = eig.values;
  for (int k = opt.first; k <= opt.last;) {
    int e = k;
    while (e + 1 < m && (lam[e + 1] - lam[e]) < opt.degenerate_rel_gap * std::abs(lam[e + 1])) ++e;
    if (e > k) {
      align_cluster(U, k, e, M, X);
      sel.clusters.push_back({k, e});
    }
    k = e + 1;
  }

  const int nk = opt.last - opt.first + 1;
  sel.corr_xyz.resize(nk, 3);
  for (int k = opt.first; k <= opt.last; ++k) {
    const NodalDomains nd = nodal_domains(adj, U.col(k), opt.small_domain_size);
    sel.nodal_count.push_back(nd.count);
    sel.small_domains.push_back(nd.small_domains);
    if (nd.count == 2) sel.candidates.push_back(k);
    for (int d = 0; d < 3; ++d) {
      const Correlation c = pearson(U.col(k), V.col(d));
      sel.corr_xyz(k - opt.first, d) = c.ok ? c.r : 0.0;
    }
  }
  sel.aligned = U.leftCols(opt.last + 1);

  if (sel.candidates.size() < 3) {
    sel.status = "NODAL";
    return sel;
  }
  double best = -1;
  for (int a : sel.candidates)
    for (int b : sel.candidates)
      for (int c : sel.candidates) {
        if (a == b || b == c || a == c) continue;
        const double score = std::abs(sel.corr_xyz(a - opt.first, 0)) + std::abs(sel.corr_xyz(b - opt.first, 1)) +
                             std::abs(sel.corr_xyz(c - opt.first, 2));
        if (score > best) {
          best = score;
          sel.index = {a, b, c};
        }
      }
  for (int d = 0; d < 3; ++d) {
    sel.corr[d] = sel.corr_xyz(sel.index[d] - opt.first, d);
    sel.sign[d] = sel.corr[d] < 0 ? -1 : 1;
  }
  sel.status = "OK";
  return sel;
}

}  // namespace cf::analysis
