#include "host/analysis/affine_fit.hpp"

#include <Eigen/QR>
#include <cmath>

#include "host/core/error.hpp"

namespace cf::analysis {

AffineFit fit_affine(const MatX3r& X, const MatX3r& Y) {
  if (X.rows() != Y.rows())
    throw UsageError("affine fit: " + std::to_string(X.rows()) + " reference vs " + std::to_string(Y.rows()) +
                     " deformed vertices (needs the same mesh)");
  if (X.rows() < 4) throw UsageError("affine fit needs at least 4 corresponding points");
  const Eigen::RowVector3d xbar = X.colwise().mean(), ybar = Y.colwise().mean();
  const Eigen::MatrixXd Xc = X.rowwise() - xbar;
  const Eigen::MatrixXd Yc = Y.rowwise() - ybar;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Xc);
  if (qr.rank() < 3)
    throw DataError("degenerate-points", "affine fit: the reference points span rank " + std::to_string(qr.rank()) +
                                             " < 3 (coplanar or collinear)");
  AffineFit fit;
  // Identical point sets (e.g. the reference member compared with itself) fit exactly the
  // identity; QR would return I + O(1e-16) and make ||M(t) - M(0)|| a rounding pattern.
  if (X == Y) return fit;
  const Eigen::MatrixXd At = qr.solve(Yc);  // 3 x 3 = A^T
  fit.A = At.transpose();
  fit.b = ybar.transpose() - fit.A * xbar.transpose();
  const Eigen::MatrixXd R = Xc * At - Yc;
  fit.rms_residual = std::sqrt(R.squaredNorm() / static_cast<double>(X.rows()));
  return fit;
}

AffineDrift affine_drift(const AffineFit& t, const AffineFit& ref) {
  AffineDrift d;
  d.frob_M = (t.M() - ref.M()).norm();
  d.frob_A = (t.A - ref.A).norm();
  d.norm_b = (t.b - ref.b).norm();
  return d;
}

}  // namespace cf::analysis
