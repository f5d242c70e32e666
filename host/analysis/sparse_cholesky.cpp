#include "host/analysis/sparse_cholesky.hpp"

#include <dlfcn.h>

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include <mutex>

#include "host/core/error.hpp"

namespace cf::analysis {

struct SparseCholesky::Impl {
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> cholmod;
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower> ldlt;
};

namespace {
// Multithreaded BLAS (OpenBLAS, Debian's default libblas alternative) splits the supernodal
// updates by thread count, so the factor - and every eigenvalue and correlation after it -
// would change in the last bits between OMP_NUM_THREADS=1 and 2 (measured: 2e-15 in the
// study's correlations). Results must not depend on the thread count, so BLAS runs on one
// thread; the analysis parallelises over its own loops instead. Looked up at run time so any
// BLAS works (the reference BLAS is single-threaded anyway).
void pin_blas_to_one_thread() {
  static std::once_flag once;
  std::call_once(once, [] {
    using SetThreads = void (*)(int);
    if (auto f = reinterpret_cast<SetThreads>(::dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(1);
  });
}
}  // namespace

SparseCholesky::SparseCholesky() : impl_(std::make_unique<Impl>()) { pin_blas_to_one_thread(); }
SparseCholesky::~SparseCholesky() = default;

namespace {
std::uint64_t pattern_signature(const SparseMatrix& A) {
  // FNV-1a over size, nonzeros, column pointers and row indices.
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](std::uint64_t x) {
    h ^= x;
    h *= 1099511628211ull;
  };
  mix(static_cast<std::uint64_t>(A.rows()));
  mix(static_cast<std::uint64_t>(A.nonZeros()));
  for (Eigen::Index j = 0; j <= A.outerSize(); ++j) mix(static_cast<std::uint64_t>(A.outerIndexPtr()[j]));
  for (Eigen::Index k = 0; k < A.nonZeros(); ++k) mix(static_cast<std::uint64_t>(A.innerIndexPtr()[k]));
  return h;
}
}  // namespace

void SparseCholesky::factor(const SparseMatrix& A, const std::string& what, bool force_simplicial) {
  if (!A.isCompressed())
    throw NumericalError("sparse Cholesky of " + what + ": the matrix must be in compressed storage");
  const std::uint64_t sig = pattern_signature(A);
  const CholeskyBackend want =
      force_simplicial ? CholeskyBackend::EigenSimplicialLDLT : CholeskyBackend::CholmodSupernodal;
  const bool reuse = analyzed_ && sig == signature_ && backend_ == want;
  analyzed_ = false;
  if (want == CholeskyBackend::CholmodSupernodal) {
    if (!reuse) {
      impl_->cholmod.analyzePattern(A);
      ++analyses_;
    }
    impl_->cholmod.factorize(A);
    if (impl_->cholmod.info() == Eigen::Success) {
      backend_ = CholeskyBackend::CholmodSupernodal;
      analyzed_ = true;
      signature_ = sig;
      return;
    }
  }
  if (!(reuse && want == CholeskyBackend::EigenSimplicialLDLT)) {
    impl_->ldlt.analyzePattern(A);
    ++analyses_;
  }
  impl_->ldlt.factorize(A);
  if (impl_->ldlt.info() != Eigen::Success)
    throw NumericalError("sparse Cholesky of " + what + " (" + std::to_string(A.rows()) +
                         " unknowns) failed in both CHOLMOD and Eigen SimplicialLDLT: the matrix "
                         "is not positive definite (check the surface for NaN or collapsed areas)");
  // LDLT of an indefinite matrix succeeds; refuse non-positive pivots.
  if ((impl_->ldlt.vectorD().array() <= 0).any())
    throw NumericalError("sparse LDLT of " + what +
                         " has non-positive pivots: the matrix is not "
                         "positive definite");
  backend_ = CholeskyBackend::EigenSimplicialLDLT;
  // The pattern is remembered only for a requested simplicial factorisation (a CHOLMOD failure
  // falling back here re-analyses next time).
  analyzed_ = want == CholeskyBackend::EigenSimplicialLDLT;
  signature_ = sig;
}

void SparseCholesky::clear() {
  impl_ = std::make_unique<Impl>();
  analyzed_ = false;
  signature_ = 0;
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
