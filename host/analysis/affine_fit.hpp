#pragma once
// Global shape change between corresponding vertex sets (same mesh, same vertex ids):
// the affine map y ~ A x + b by centred least squares.
//   X, Y  #V x 3  (reference and deformed positions; row i of both is the same vertex)
//   A = (Y_c^T X_c)(X_c^T X_c)^-1, solved as X_c A^T = Y_c by Householder QR (column-pivoted),
//   with X_c = X - xbar, Y_c = Y - ybar (plain means); b = ybar - A xbar; M = [A | b] (3 x 4).
// Centring matters: an un-centred fit loses ~4 digits with an offset of 1e5.
// Drift between two fits (the paper reports ||M(t) - M(0)||_F <= 0.04):
//   frob_M = ||M(t) - M(0)||_F, frob_A = ||A(t) - A(0)||_F (unitless),
//   norm_b = ||b(t) - b(0)|| (length units).
#include <Eigen/Core>

#include "host/mesh/surface_mesh.hpp"

namespace cf::analysis {

struct AffineFit {
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 3, 4> M() const {
    Eigen::Matrix<double, 3, 4> m;
    m << A, b;
    return m;
  }
  double rms_residual = 0;  ///< sqrt(mean_i |A x_i + b - y_i|^2)
};

/// Throws UsageError when the row counts differ, DataError when X is degenerate (rank < 3).
AffineFit fit_affine(const MatX3r& X, const MatX3r& Y);

struct AffineDrift {
  double frob_M = 0, frob_A = 0, norm_b = 0;
};

AffineDrift affine_drift(const AffineFit& t, const AffineFit& ref);

}  // namespace cf::analysis
