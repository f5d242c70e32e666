#include "host/analysis/sparse_cholesky.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>

#include "host/core/error.hpp"

namespace cf::analysis {

struct SparseCholesky::Impl {
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> cholmod;
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower> ldlt;
};

SparseCholesky::SparseCholesky() : impl_(std::make_unique<Impl>()) {}
SparseCholesky::~SparseCholesky() = default;

void SparseCholesky::factor(const SparseMatrix& A, const std::string& what, bool force_simplicial) {
  if (!force_simplicial) {
    impl_->cholmod.compute(A);
    if (impl_->cholmod.info() == Eigen::Success) {
      backend_ = CholeskyBackend::CholmodSupernodal;
      return;
    }
  }
  impl_->ldlt.compute(A);
  if (impl_->ldlt.info() != Eigen::Success)
    throw NumericalError("sparse Cholesky of " + what + " (" + std::to_string(A.rows()) +
                         " unknowns) failed in both CHOLMOD and Eigen SimplicialLDLT: the matrix "
                         "is not positive definite (check the surface for NaN or collapsed areas)");
  // LDLT of an indefinite matrix succeeds; refuse non-positive pivots.
  if ((impl_->ldlt.vectorD().array() <= 0).any())
    throw NumericalError("sparse LDLT of " + what + " has non-positive pivots: the matrix is not "
                         "positive definite");
  backend_ = CholeskyBackend::EigenSimplicialLDLT;
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& b) const {
  if (backend_ == CholeskyBackend::CholmodSupernodal) return impl_->cholmod.solve(b);
  return impl_->ldlt.solve(b);
}

void SparseCholesky::solve_in_place(double* x, Eigen::Index n) const {
  Eigen::Map<Eigen::VectorXd> v(x, n);
  if (backend_ == CholeskyBackend::CholmodSupernodal) {
    Eigen::VectorXd r = impl_->cholmod.solve(v);
    v = r;
  } else {
    Eigen::VectorXd r = impl_->ldlt.solve(v);
    v = r;
  }
}

std::string SparseCholesky::backend_name() const {
  return backend_ == CholeskyBackend::CholmodSupernodal ? "cholmod-supernodal" : "eigen-simplicial-ldlt";
}

}  // namespace cf::analysis
