#include "host/analysis/smoothing.hpp"

#include <cmath>
#include <numbers>

#include "host/analysis/sparse_cholesky.hpp"
#include "host/core/error.hpp"

namespace cf::analysis {

real_t default_smoothing_time(real_t area) { return 5e-4 * area / (4.0 * std::numbers::pi); }

void heat_smooth(const SparseMatrix& K, const SparseMatrix& M, Eigen::MatrixXd& U, const SmoothingOptions& opt,
                 SparseCholesky* workspace) {
  if (opt.steps < 1) throw UsageError("smoothing needs at least 1 step (got " + std::to_string(opt.steps) + ")");
  if (!(opt.total_time >= 0) || !std::isfinite(opt.total_time))
    throw UsageError("smoothing time must be finite and >= 0 (got " + std::to_string(opt.total_time) + ")");
  if (opt.total_time == 0) return;
  const double dtau = opt.total_time / opt.steps;
  SparseCholesky local;
  SparseCholesky& chol = workspace ? *workspace : local;
  {
    const SparseMatrix A = M + dtau * K;
    chol.factor(A, "the smoothing matrix M + dtau K", opt.force_simplicial);
  }
  // Row-major copy of M: the product gathers each row's sum in a register instead of scattering
  // into the result, with the same operations in the same order (the same bits).
  const Eigen::SparseMatrix<double, Eigen::RowMajor> Mr = M;
  for (int s = 0; s < opt.steps; ++s) {
    Eigen::MatrixXd rhs = Mr * U;
    U = chol.solve(rhs);
  }
}

Eigen::VectorXd heat_smooth(const SparseMatrix& K, const SparseMatrix& M, const Eigen::VectorXd& u,
                            const SmoothingOptions& opt, SparseCholesky* workspace) {
  Eigen::MatrixXd U = u;
  heat_smooth(K, M, U, opt, workspace);
  return U.col(0);
}

}  // namespace cf::analysis
