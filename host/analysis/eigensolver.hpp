#pragma once
// Laplace-Beltrami eigenpairs of a closed surface: K u = lambda M u (K, M: operators.hpp),
// the `num_pairs` smallest, lambda_0 = 0 <= lambda_1 <= ... ascending.
//
// Method: ARPACK dsaupd/dseupd, shift-invert generalised mode 3 (bmat = 'G', which = 'LM'),
// OP = (K - sigma M)^-1 M with K - sigma M factored once (CHOLMOD supernodal; Eigen
// SimplicialLDLT fallback), on the copy centred at the area-weighted centroid and scaled to
// area 4 pi (then lambda_1 ~ 2 for brain-like shapes and sigma = -0.01 is scale-consistent).
// P1 K is invariant under translation and scaling and M scales with length^2, so the copy's
// operators are K and s^2 M, s^2 = 4 pi / area: no re-assembly is needed.
// Outputs are rescaled back to the input surface: values in 1/length^2, vectors
// M-orthonormal for the input's M (U^T M U = I).
// Sign convention: each eigenvector's entry of largest magnitude is positive (deterministic).
// ARPACK keeps state in Fortran SAVE variables (not re-entrant): solves are serialised by a
// process-wide mutex.
#include <Eigen/Core>
#include <string>

#include "host/analysis/operators.hpp"

namespace cf::analysis {

struct EigenOptions {
  int num_pairs = 10;             ///< eigenpairs requested (10 when lambda_0 + six are needed)
  real_t sigma = -0.01;           ///< shift on the area-4pi copy; must be < 0 (K - sigma M SPD)
  real_t tol = 1e-12;             ///< ARPACK relative accuracy of the Ritz values
  int ncv = 0;                    ///< Lanczos basis size; 0: max(2 num_pairs + 1, 20), <= #V
  int max_iterations = 3000;      ///< implicit restarts
  bool force_simplicial = false;  ///< skip CHOLMOD (tests the fallback)
  // Post-check thresholds (on the area-4pi copy):
  real_t max_residual = 1e-8;         ///< ||K u - lambda M u|| / ||M u||
  real_t max_lambda0_ratio = 1e-6;    ///< |lambda_0| / lambda_1
  real_t max_orthonormality = 1e-10;  ///< max |U^T M U - I|
};

struct EigenResult {
  Eigen::VectorXd values;                              ///< num_pairs, ascending, 1/length^2 of the input surface
  Eigen::MatrixXd vectors;                             ///< #V x num_pairs, column k = u_k, U^T M U = I (input M)
  real_t scale = 1;                                    ///< s: the copy is (x - centroid) * s, area 4 pi
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< area-weighted centroid of the input
  real_t max_residual = 0;                             ///< max_k ||K u_k - lambda_k M u_k|| / ||M u_k|| on the copy
  real_t lambda0_ratio = 0;                            ///< |lambda_0| / lambda_1
  real_t orthonormality_error = 0;                     ///< max |U^T M U - I|
  bool checks_passed = false;                          ///< all three post-checks within EigenOptions thresholds
  std::string backend;                                 ///< "cholmod-supernodal" or "eigen-simplicial-ldlt"
  int iterations = 0;                                  ///< ARPACK restarts used
  int operator_applications = 0;                       ///< OP x products (one Cholesky solve each)
};

/// Solves K u = lambda M u. `V` (#V x 3) gives the centroid recorded in the result (the
/// eigenpairs do not depend on it). Throws NumericalError when ARPACK fails or does not
/// converge, UsageError for bad options; post-check failures are reported in the result.
/// `workspace` (optional): a factorisation object whose symbolic analysis is reused when its
/// last matrix had the same pattern (e.g. after heat_smooth); it is cleared (memory released)
/// before the post-checks.
class SparseCholesky;
EigenResult laplace_beltrami_eigenpairs(const SparseMatrix& K, const SparseMatrix& M, const MatX3r& V,
                                        const EigenOptions& opt = {}, SparseCholesky* workspace = nullptr);

}  // namespace cf::analysis
