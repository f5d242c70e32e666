#pragma once
// Sparse symmetric positive-definite factorisation used by the heat smoothing and the
// shift-invert eigensolver: CHOLMOD supernodal Cholesky (SuiteSparse, through Eigen's
// CholmodSupport wrapper), with Eigen's SimplicialLDLT as the fallback when CHOLMOD reports
// failure (or when forced, for testing). A is #n x #n, symmetric; its lower triangle is read.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>

#include "host/analysis/operators.hpp"

namespace cf::analysis {

enum class CholeskyBackend { CholmodSupernodal, EigenSimplicialLDLT };

class SparseCholesky {
 public:
  SparseCholesky();
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  /// Factors A. Throws NumericalError naming `what` when neither backend succeeds (A not
  /// positive definite). force_simplicial skips CHOLMOD. When A has the same sparsity pattern
  /// as the previous call's matrix (same size, nonzeros and a 64-bit hash of the index arrays)
  /// the symbolic analysis (fill-reducing ordering: AMD, or METIS on large meshes, which
  /// costs about as much as the numeric factorisation) is reused and only the numeric
  /// factorisation is redone: the smoothing matrix M + dtau K and the shifted K - sigma M share
  /// their pattern.
  void factor(const SparseMatrix& A, const std::string& what, bool force_simplicial = false);

  /// Releases the factor (memory) and forgets the pattern.
  void clear();

  /// Number of symbolic analyses done so far (for tests of the reuse).
  int analyses() const { return analyses_; }

  /// x = A^-1 b for b with #n rows (any number of columns).
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const;
  /// In-place single right-hand side (length #n), used in the Lanczos loop.
  void solve_in_place(double* x, Eigen::Index n) const;

  CholeskyBackend backend() const { return backend_; }
  std::string backend_name() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  CholeskyBackend backend_ = CholeskyBackend::CholmodSupernodal;
  bool analyzed_ = false;
  std::uint64_t signature_ = 0;
  int analyses_ = 0;
};

}  // namespace cf::analysis
