#pragma once
// Compressible neo-Hookean law of model.md §4 (the default), with the invertible-FEM extension
// for degenerate/inverted elements; the contract it fulfils is in material.hpp.
//
// Energy density per unit grown reference volume
//     W(F) = mu/2 (J^{-2/3} tr B - 3) + K/2 (J - 1)^2,
// parameters mu (shear modulus, from gm: ShearModulus), K (bulk modulus), eps (threshold).
// Regular branch (lambda_min(B) > eps^2 and J > 0):
//     P = mu J^{-2/3} (F - tr B/3 F^{-T}) + K (Ja - 1) J F^{-T}
// which equals J T F^{-T} with the Cauchy stress T of model.md (uses B F^{-T} = F and
// J F^{-T} = cof F, so no inverse is formed).
// Inverted branch: the deviatoric energy is extrapolated linearly in s1 below eps (model.md §4
// formulas for P̂1..P̂3, the general form in material.hpp).
#include <cmath>

#include "kernels/material.hpp"

namespace cf {

struct NeoHookean {
  real_t K = 5.0;    ///< bulk modulus (normalised units)
  real_t eps = 0.1;  ///< singular-value threshold of the invertible extension

  static NeoHookean from(const MaterialParams& m) { return {m.K, m.eps}; }

  static constexpr bool kUsesI2 = false;

  /// Regular-branch P = a F + c cof F (see header); mu: shear modulus of this element, Ja:
  /// averaged J. a = mu J^{-2/3}, c = K (Ja - 1) - a tr B / (3 J) (y^3 = 1/J).
  CF_SIMD_INLINE StressCoefficients stress_coefficients(const RegularInvariants& k, real_t mu, real_t Ja) const {
    const real_t y = k.y;
    const real_t c1 = mu * y * y;
    return {c1, 0.0, K * (Ja - 1.0) - c1 * k.I1 * (y * y * y) * (1.0 / 3.0)};
  }

  /// Extrapolated principal stresses P̂ (model.md §4); s(0) = s1 the smallest (signed).
  Vec3 principal_stress_extrapolated(const Vec3& s, real_t mu, real_t Ja) const {
    const real_t s1 = s(0), s2 = s(1), s3 = s(2), e = eps;
    const real_t q = portable_cbrt(e * s2 * s3) * portable_cbrt(e * s2 * s3);
    const real_t p = K * (Ja - 1.0);
    Vec3 P;
    P(0) = mu / (3 * q) * (2 * e - s2 * s2 / e - s3 * s3 / e) + p * s2 * s3;
    P(1) = mu / (3 * q) * (2 * s2 - e * e / s2 - s3 * s3 / s2) +
           mu / (9 * q) * (-4 * e / s2 - 4 * s2 / e + 2 * s3 * s3 / (e * s2)) * (s1 - e) + p * s1 * s3;
    P(2) = mu / (3 * q) * (2 * s3 - e * e / s3 - s2 * s2 / s3) +
           mu / (9 * q) * (-4 * e / s3 - 4 * s3 / e + 2 * s2 * s2 / (e * s3)) * (s1 - e) + p * s1 * s2;
    return P;
  }

  Mat3 stress(const Mat3& F, real_t mu, real_t Ja, bool* used_inverted_branch = nullptr) const {
    return law_stress(*this, F, mu, Ja, used_inverted_branch);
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
    const real_t q = portable_cbrt(e * s2 * s3) * portable_cbrt(e * s2 * s3);
    const real_t wdev_eps = mu / 2 * ((e * e + s2 * s2 + s3 * s3) / q - 3.0);
    const real_t dwdev = mu / (3 * q) * (2 * e - s2 * s2 / e - s3 * s3 / e);
    const real_t J = s1 * s2 * s3;
    return wdev_eps + dwdev * (s1 - e) + K / 2 * (J - 1) * (J - 1);
  }
};

}  // namespace cf
