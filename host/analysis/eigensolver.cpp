#include "host/analysis/eigensolver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <numbers>
#include <numeric>
#include <vector>

#include "host/analysis/sparse_cholesky.hpp"
#include "host/core/error.hpp"

// ARPACK (Fortran 77, libarpack2): symmetric reverse-communication driver and its
// post-processor. gfortran passes CHARACTER lengths as trailing hidden size_t arguments.
extern "C" {
void dsaupd_(int* ido, const char* bmat, const int* n, const char* which, const int* nev, const double* tol,
             double* resid, const int* ncv, double* v, const int* ldv, int* iparam, int* ipntr, double* workd,
             double* workl, const int* lworkl, int* info, size_t bmat_len, size_t which_len);
void dseupd_(const int* rvec, const char* howmny, int* select, double* d, double* z, const int* ldz,
             const double* sigma, const char* bmat, const int* n, const char* which, const int* nev, const double* tol,
             double* resid, const int* ncv, double* v, const int* ldv, int* iparam, int* ipntr, double* workd,
             double* workl, const int* lworkl, int* info, size_t howmny_len, size_t bmat_len, size_t which_len);
}

namespace cf::analysis {

namespace {
using RowMajorSparse = Eigen::SparseMatrix<double, Eigen::RowMajor>;
std::mutex& arpack_mutex() {
  static std::mutex m;
  return m;
}
}  // namespace

EigenResult laplace_beltrami_eigenpairs(const SparseMatrix& K, const SparseMatrix& M, const MatX3r& V,
                                        const EigenOptions& opt, SparseCholesky* workspace) {
  const int n = static_cast<int>(K.rows());
  const int nev = opt.num_pairs;
  if (nev < 2) throw UsageError("need at least 2 eigenpairs (got " + std::to_string(nev) + ")");
  if (nev >= n - 1)
    throw UsageError("asked for " + std::to_string(nev) + " eigenpairs of a surface with only " + std::to_string(n) +
                     " vertices");
  if (!(opt.sigma < 0))
    throw UsageError("the eigen shift sigma must be < 0 (K - sigma M must be positive definite); got " +
                     std::to_string(opt.sigma));
  const int ncv = std::min(n, opt.ncv > 0 ? std::max(opt.ncv, nev + 2) : std::max(2 * nev + 1, 20));

  EigenResult res;
  // Area-4pi copy: M' = s^2 M.
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(n);
  const Eigen::VectorXd m1 = M * ones;  // per-vertex mass (row sums)
  const double area = m1.sum();
  if (!(area > 0) || !std::isfinite(area))
    throw NumericalError("the surface's mass matrix has total " + std::to_string(area) +
                         " (needs a positive finite area)");
  res.centroid = (V.transpose() * m1) / area;
  const double s2 = 4.0 * std::numbers::pi / area;
  res.scale = std::sqrt(s2);
  // Memory: M' = s^2 M is applied as s^2 (M x) (no scaled copy), and the factor, the
  // shifted matrix and ARPACK's Lanczos basis are released before the post-checks allocate.
  std::unique_ptr<SparseCholesky> owned;
  if (!workspace) owned = std::make_unique<SparseCholesky>();
  SparseCholesky* chol = workspace ? workspace : owned.get();
  {
    const SparseMatrix A = K - (opt.sigma * s2) * M;
    chol->factor(A, "K - sigma M (shift-invert eigensolver)", opt.force_simplicial);
  }
  res.backend = chol->backend_name();

  // Reverse communication.
  int ido = 0, info = 0;
  const char bmat = 'G';
  const char which[2] = {'L', 'M'};
  const int ldv = n;
  std::vector<double> resid(n), v(static_cast<size_t>(n) * ncv), workd(3 * static_cast<size_t>(n));
  const int lworkl = ncv * (ncv + 8);
  std::vector<double> workl(lworkl);
  int iparam[11] = {0}, ipntr[11] = {0};
  iparam[0] = 1;                   // exact shifts
  iparam[2] = opt.max_iterations;  // max restarts
  iparam[6] = 3;                   // mode 3: shift-invert, generalised
  const double tol = opt.tol;
  // Deterministic start vector (info = 1): ARPACK's own random start continues a generator
  // kept in SAVE variables, so repeated solves would differ at rounding level.
  {
    std::uint64_t state = 0x9E3779B97F4A7C15ull;
    for (int i = 0; i < n; ++i) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      resid[i] = static_cast<double>(state >> 11) * 0x1.0p-53 - 0.5;
    }
    info = 1;
  }

  // Row-major copies of M and K for the products: a row-major product gathers each y_i in a
  // register (y_i = sum_j A_ij x_j, j ascending) where the column-major one scatters into y
  // (y_i += A_ij x_j, j ascending): the same operations in the same order, so the same bits,
  // at a fraction of the memory traffic. (ARPACK asks for about three M x per OP x.)
  const RowMajorSparse Mr = M;
  std::lock_guard<std::mutex> lock(arpack_mutex());
  Eigen::VectorXd tmp(n);
  int applications = 0;
  while (true) {
    dsaupd_(&ido, &bmat, &n, which, &nev, &tol, resid.data(), &ncv, v.data(), &ldv, iparam, ipntr, workd.data(),
            workl.data(), &lworkl, &info, 1, 2);
    if (ido == -1 || ido == 1) {
      // y = (K - sigma M)^-1 M x; for ido = 1, M x is already at ipntr[2].
      Eigen::Map<const Eigen::VectorXd> x(&workd[ipntr[0] - 1], n);
      Eigen::Map<Eigen::VectorXd> y(&workd[ipntr[1] - 1], n);
      if (ido == 1) {
        y = Eigen::Map<const Eigen::VectorXd>(&workd[ipntr[2] - 1], n);
      } else {
        tmp.noalias() = Mr * x;
        y = s2 * tmp;
      }
      chol->solve_in_place(y.data(), n);
      ++applications;
    } else if (ido == 2) {
      Eigen::Map<const Eigen::VectorXd> x(&workd[ipntr[0] - 1], n);
      Eigen::Map<Eigen::VectorXd> y(&workd[ipntr[1] - 1], n);
      tmp.noalias() = Mr * x;
      y = s2 * tmp;
    } else {
      break;
    }
  }
  if (info < 0)
    throw NumericalError("ARPACK dsaupd failed with info = " + std::to_string(info) + " (n = " + std::to_string(n) +
                         ", nev = " + std::to_string(nev) + ", ncv = " + std::to_string(ncv) + ")");
  if (info == 1)
    throw NumericalError("ARPACK did not converge in " + std::to_string(opt.max_iterations) + " restarts (" +
                         std::to_string(iparam[4]) + " of " + std::to_string(nev) +
                         " eigenpairs converged); raise max_iterations or loosen tol");
  res.iterations = iparam[2];
  res.operator_applications = applications;

  const int rvec = 1;
  const char howmny = 'A';
  std::vector<int> select(ncv);
  std::vector<double> d(nev);
  // Z = V: dseupd may write the Ritz vectors into the first nev columns of the Lanczos basis
  // (ARPACK's documented aliasing), which saves #V x nev doubles.
  const double sigma = opt.sigma;
  int info2 = 0;
  dseupd_(&rvec, &howmny, select.data(), d.data(), v.data(), &ldv, &sigma, &bmat, &n, which, &nev, &tol, resid.data(),
          &ncv, v.data(), &ldv, iparam, ipntr, workd.data(), workl.data(), &lworkl, &info2, 1, 1, 2);
  if (info2 != 0) throw NumericalError("ARPACK dseupd failed with info = " + std::to_string(info2));
  chol->clear();
  workl = {};
  workd = {};
  const int nconv = iparam[4];
  if (nconv < nev)
    throw NumericalError("ARPACK converged " + std::to_string(nconv) + " of " + std::to_string(nev) + " eigenpairs");

  // Sort ascending (dseupd's order is ascending in practice; do not rely on it).
  std::vector<int> order(nev);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return d[a] < d[b]; });
  Eigen::Map<const Eigen::MatrixXd> Z(v.data(), n, nev);
  Eigen::VectorXd lam(nev);
  res.vectors.resize(n, nev);
  Eigen::MatrixXd& U = res.vectors;  // eigenvectors of the copy, rescaled at the end
  for (int k = 0; k < nev; ++k) {
    lam[k] = d[order[k]];
    U.col(k) = Z.col(order[k]);
    // Deterministic sign: the entry of largest magnitude is positive.
    Eigen::Index imax = 0;
    U.col(k).cwiseAbs().maxCoeff(&imax);
    if (U(imax, k) < 0) U.col(k) = -U.col(k);
  }
  v = {};

  // Post-checks on the copy, one column at a time (no #V x k temporaries).
  double rmax = 0;
  Eigen::MatrixXd G(nev, nev);
  Eigen::VectorXd mu(n), ku(n);
  {
    const RowMajorSparse Kr = K;
    for (int k = 0; k < nev; ++k) {
      mu.noalias() = Mr * U.col(k);
      mu *= s2;
      ku.noalias() = Kr * U.col(k);
      rmax = std::max(rmax, (ku - lam[k] * mu).norm() / mu.norm());
      G.col(k) = U.transpose() * mu;
    }
  }
  res.max_residual = rmax;
  res.orthonormality_error = (G - Eigen::MatrixXd::Identity(nev, nev)).cwiseAbs().maxCoeff();
  res.lambda0_ratio = std::abs(lam[0]) / lam[1];
  res.checks_passed = res.max_residual < opt.max_residual && res.lambda0_ratio < opt.max_lambda0_ratio &&
                      res.orthonormality_error < opt.max_orthonormality;

  // Back to the input surface: lambda = s^2 lambda', u = s u' (U^T M U = I).
  res.values = s2 * lam;
  U *= res.scale;
  return res;
}

}  // namespace cf::analysis
