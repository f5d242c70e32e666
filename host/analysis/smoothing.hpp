#pragma once
// Heat-equation smoothing of textures on a surface:  M du/dtau = -K u  (K, M: operators.hpp),
// implicit Euler with step dtau = T / N, N steps:  u <- (M + dtau K)^-1 M u, with M + dtau K
// factored once (sparse_cholesky.hpp).
//   T (total_time) is in length^2 units of the surface: the smoothing length is ~ sqrt(2 T),
//   so surfaces of different resolution get the same smoothing.
//   Invariants: 1^T M u is conserved (exactly, up to rounding: 1^T K = 0); the M-weighted
//   variance decreases; an eigenvector phi_k (K phi = lambda M phi) is scaled by exactly
//   (1 + dtau lambda_k)^-N.
// M may be the consistent or the lumped (diagonal) mass; both keep these invariants.
#include <Eigen/Core>

#include "host/analysis/operators.hpp"

namespace cf::analysis {

struct SmoothingOptions {
  real_t total_time = 0;          ///< T in length^2 (0: no smoothing)
  int steps = 10;                 ///< N >= 1
  bool force_simplicial = false;  ///< use Eigen SimplicialLDLT instead of CHOLMOD
};

/// Default T for a pair of surfaces: 5e-4 R^2 with R = sqrt(area / 4 pi) the radius of the
/// sphere of equal area (smoothing length sqrt(2T) = 0.032 R, about 1.6 mm on a 50 mm brain).
real_t default_smoothing_time(real_t area);

class SparseCholesky;

/// Smooths each column of U (#V x m) in place. `workspace` (optional) is the factorisation
/// object to use, so that a later factorisation with the same pattern (the eigensolver's
/// K - sigma M) reuses its symbolic analysis; it holds M + dtau K's factor afterwards.
void heat_smooth(const SparseMatrix& K, const SparseMatrix& M, Eigen::MatrixXd& U, const SmoothingOptions& opt,
                 SparseCholesky* workspace = nullptr);

/// Convenience for one texture (#V).
Eigen::VectorXd heat_smooth(const SparseMatrix& K, const SparseMatrix& M, const Eigen::VectorXd& u,
                            const SmoothingOptions& opt, SparseCholesky* workspace = nullptr);

}  // namespace cf::analysis
