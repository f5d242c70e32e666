#pragma once
// Compressible neo-Hookean law of model.md §4, with the invertible-FEM extension for
// degenerate/inverted elements. A small struct that knows no mesh (MFEM hooke habit): the
// element kernels call it per tet.
//
// Conventions: F is the 3x3 deformation gradient (Eigen column-major Matrix3d), J = det F,
// B = F F^T. Energy density per unit grown reference volume
//     W(F) = mu/2 (J^{-2/3} tr B - 3) + K/2 (J - 1)^2,
// first Piola stress P = dW/dF. In the solver the pressure term uses the nodally averaged Ja
// instead of J (anti-locking); with Ja = J, P is exactly dW/dF of `energy()`.
//
// Regular branch (lambda_min(B) > eps^2 and J > 0):
//     P = mu J^{-2/3} (F - tr B/3 F^{-T}) + K (Ja - 1) J F^{-T}
// which equals J T F^{-T} with the Cauchy stress T of model.md (uses B F^{-T} = F and
// J F^{-T} = cof F, so no inverse is formed).
// Inverted branch: F = U diag(s) V^T with det U = det V = +1, s1 the smallest singular value,
// negated when det F < 0; the deviatoric energy is extrapolated linearly in s1 below eps
// (model.md §4 formulas for P̂1..P̂3); P = U diag(P̂) V^T.
#include <Eigen/Dense>  // Core, LU (determinant, inverse), SVD, Geometry (cross)
#include <cmath>

#include "kernels/types.hpp"

namespace cf {

using Mat3 = Eigen::Matrix<real_t, 3, 3>;
using Vec3 = Eigen::Matrix<real_t, 3, 1>;

/// Cofactor matrix of F: cof F = J F^{-T} (defined also for singular F).
inline Mat3 cofactor(const Mat3& F) {
  Mat3 C;
  C(0, 0) = F(1, 1) * F(2, 2) - F(1, 2) * F(2, 1);
  C(0, 1) = F(1, 2) * F(2, 0) - F(1, 0) * F(2, 2);
  C(0, 2) = F(1, 0) * F(2, 1) - F(1, 1) * F(2, 0);
  C(1, 0) = F(0, 2) * F(2, 1) - F(0, 1) * F(2, 2);
  C(1, 1) = F(0, 0) * F(2, 2) - F(0, 2) * F(2, 0);
  C(1, 2) = F(0, 1) * F(2, 0) - F(0, 0) * F(2, 1);
  C(2, 0) = F(0, 1) * F(1, 2) - F(0, 2) * F(1, 1);
  C(2, 1) = F(0, 2) * F(1, 0) - F(0, 0) * F(1, 2);
  C(2, 2) = F(0, 0) * F(1, 1) - F(0, 1) * F(1, 0);
  return C;
}

/// True when the regular branch applies: B - eps^2 I positive definite (all three leading
/// principal minors > 0, Sylvester; equivalent to lambda_min(B) > eps^2) and det F > 0.
/// The same test, written out on scalars, is used inside the vectorised element kernel.
inline bool nh_regular_branch(const Mat3& F, real_t eps) {
  const Mat3 B = F * F.transpose();
  const real_t e2 = eps * eps;
  const real_t b00 = B(0, 0) - e2, b11 = B(1, 1) - e2, b22 = B(2, 2) - e2;
  const real_t d1 = b00;
  const real_t d2 = b00 * b11 - B(0, 1) * B(0, 1);
  const real_t d3 = b00 * (b11 * b22 - B(1, 2) * B(1, 2)) - B(0, 1) * (B(0, 1) * b22 - B(1, 2) * B(0, 2)) +
                    B(0, 2) * (B(0, 1) * B(1, 2) - b11 * B(0, 2));
  return d1 > 0 && d2 > 0 && d3 > 0 && F.determinant() > 0;
}

/// Signed SVD F = U diag(s) V^T with det U = det V = +1 and s(0) the smallest |value| (negative
/// when det F < 0); s(1), s(2) >= 0.
inline void signed_svd(const Mat3& F, Mat3& U, Vec3& s, Mat3& V) {
  Eigen::JacobiSVD<Mat3> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec3 sv = svd.singularValues();  // descending, >= 0
  Mat3 Uf = svd.matrixU(), Vf = svd.matrixV();
  // Reorder so index 0 is the smallest.
  U.col(0) = Uf.col(2);
  U.col(1) = Uf.col(1);
  U.col(2) = Uf.col(0);
  V.col(0) = Vf.col(2);
  V.col(1) = Vf.col(1);
  V.col(2) = Vf.col(0);
  s = Vec3(sv(2), sv(1), sv(0));
  // Swapping columns 0 and 2 flips both determinants together: fix each to +1 by negating
  // its column 0 and the smallest singular value.
  if (U.determinant() < 0) {
    U.col(0) = -U.col(0);
    s(0) = -s(0);
  }
  if (V.determinant() < 0) {
    V.col(0) = -V.col(0);
    s(0) = -s(0);
  }
}

struct NeoHookean {
  real_t K = 5.0;    ///< bulk modulus (normalised units)
  real_t eps = 0.1;  ///< singular-value threshold of the invertible extension

  /// Regular branch P (see header). mu: shear modulus of this element, Ja: averaged J.
  Mat3 stress_regular(const Mat3& F, real_t mu, real_t Ja) const {
    const real_t J = F.determinant();
    const Mat3 C = cofactor(F);
    const real_t J23 = std::pow(J, -2.0 / 3.0);
    const real_t trB = F.squaredNorm();
    return mu * J23 * F - (mu * J23 * trB / (3.0 * J)) * C + K * (Ja - 1.0) * C;
  }

  /// Extrapolated principal stresses P̂ (model.md §4); s(0) = s1 the smallest (signed).
  Vec3 principal_stress_extrapolated(const Vec3& s, real_t mu, real_t Ja) const {
    const real_t s1 = s(0), s2 = s(1), s3 = s(2), e = eps;
    const real_t q = std::cbrt(e * s2 * s3) * std::cbrt(e * s2 * s3);
    const real_t p = K * (Ja - 1.0);
    Vec3 P;
    P(0) = mu / (3 * q) * (2 * e - s2 * s2 / e - s3 * s3 / e) + p * s2 * s3;
    P(1) = mu / (3 * q) * (2 * s2 - e * e / s2 - s3 * s3 / s2) +
           mu / (9 * q) * (-4 * e / s2 - 4 * s2 / e + 2 * s3 * s3 / (e * s2)) * (s1 - e) + p * s1 * s3;
    P(2) = mu / (3 * q) * (2 * s3 - e * e / s3 - s2 * s2 / s3) +
           mu / (9 * q) * (-4 * e / s3 - 4 * s3 / e + 2 * s2 * s2 / (e * s3)) * (s1 - e) + p * s1 * s2;
    return P;
  }

  /// Inverted/degenerate branch P via the signed SVD.
  Mat3 stress_inverted(const Mat3& F, real_t mu, real_t Ja) const {
    Mat3 U, V;
    Vec3 s;
    signed_svd(F, U, s, V);
    const Vec3 Ph = principal_stress_extrapolated(s, mu, Ja);
    return U * Ph.asDiagonal() * V.transpose();
  }

  /// P with branch selection; `used_inverted_branch` reports which branch ran.
  Mat3 stress(const Mat3& F, real_t mu, real_t Ja, bool* used_inverted_branch = nullptr) const {
    const bool reg = nh_regular_branch(F, eps);
    if (used_inverted_branch) *used_inverted_branch = !reg;
    return reg ? stress_regular(F, mu, Ja) : stress_inverted(F, mu, Ja);
  }

  /// Energy density W(F) consistent with stress(F, mu, J): the regular formula, or, in the
  /// inverted branch, W_dev(eps, s2, s3) + dW_dev/ds1(eps, s2, s3) (s1 - eps) + K/2 (J - 1)^2
  /// with J = s1 s2 s3 (signed).
  real_t energy(const Mat3& F, real_t mu) const {
    if (nh_regular_branch(F, eps)) {
      const real_t J = F.determinant();
      return mu / 2 * (std::pow(J, -2.0 / 3.0) * F.squaredNorm() - 3.0) + K / 2 * (J - 1) * (J - 1);
    }
    Mat3 U, V;
    Vec3 s;
    signed_svd(F, U, s, V);
    const real_t s1 = s(0), s2 = s(1), s3 = s(2), e = eps;
    const real_t q = std::cbrt(e * s2 * s3) * std::cbrt(e * s2 * s3);
    const real_t wdev_eps = mu / 2 * ((e * e + s2 * s2 + s3 * s3) / q - 3.0);
    const real_t dwdev = mu / (3 * q) * (2 * e - s2 * s2 / e - s3 * s3 / e);
    const real_t J = s1 * s2 * s3;
    return wdev_eps + dwdev * (s1 - e) + K / 2 * (J - 1) * (J - 1);
  }
};

}  // namespace cf
