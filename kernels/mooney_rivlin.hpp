#pragma once
// Compressible Mooney-Rivlin law with the invertible-FEM extension; the contract it fulfils is
// in material.hpp.
//
// Source: the two-invariant Mooney-Rivlin energy in the form used for brain tissue by
// Mihai, Budday, Holzapfel, Kuhl, Goriely, "A family of hyperelastic models for human brain
// tissue", J. Mech. Phys. Solids 106 (2017) 60-79, W = C1/2 (I1 - 3) + C2/2 (I2 - 3) with shear
// modulus mu = C1 + C2, and fitted to porcine brain in simple shear by Destrade, Gilchrist,
// Murphy, Rashid, Saccomandi, "Extreme softness of brain matter in simple shear", Int. J.
// Non-Linear Mech. 75 (2015) 54-58. Made compressible here as the neo-Hookean law of model.md
// §4 is: isochoric invariants and the same volumetric term.
//
// Energy density per unit grown reference volume, with Ī1 = J^{-2/3} tr B,
// Ī2 = J^{-4/3} (tr(B)^2 - tr(B^2)) / 2:
//     W(F) = mu/2 [(1 - beta) (Ī1 - 3) + beta (Ī2 - 3)] + K/2 (J - 1)^2
// Parameters: mu (shear modulus at small strain, from gm: ShearModulus), beta = C2/(C1 + C2)
// in [0, 1] (MaterialParams::mr_beta; beta = 0 is the neo-Hookean energy), K, eps.
// Regular branch, with y = J^{-1/3} (y^3 = 1/J), F^{-T} = y^3 cof F, dI1/dF = 2 F,
// dI2/dF = 2 (I1 F - B F):
//     P = a1 F + b2 (I1 F - B F) - (a1 I1/3 + 2 b2 I2/3) y^3 cof F + K (Ja - 1) cof F,
//     a1 = mu (1 - beta) y^2, b2 = mu beta y^4, I1 = tr B, I2 = (I1^2 - tr B^2)/2.
// Inverted branch: principal stresses of the linear extension in s1 (material.hpp) with the
// derivatives of Ī1, Ī2 in the principal stretches s = (s1, s2, s3), J = s1 s2 s3,
// S1 = sum s_i^2, S2 = sum_{i<j} s_i^2 s_j^2:
//     dĪ1/ds_i = J^{-2/3} (2 s_i - 2/3 S1 / s_i)
//     dĪ2/ds_i = J^{-4/3} (2 s_i (S1 - s_i^2) - 4/3 S2 / s_i)
//     d2Ī1/ds1ds_j = J^{-2/3} (-2/(3 s1) (2 s_j - 2/3 S1/s_j) - 4/3 s1/s_j)
//     d2Ī2/ds1ds_j = J^{-4/3} (-4/(3 s1) (2 s_j (S1 - s_j^2) - 4/3 S2/s_j) + 4 s1 s_j
//                              - 8/3 s1 (S1 - s1^2)/s_j)          (j = 2, 3)
#include <cmath>

#include "kernels/material.hpp"

namespace cf {

struct MooneyRivlin {
  real_t K = 5.0;     ///< bulk modulus (normalised units)
  real_t eps = 0.1;   ///< singular-value threshold of the invertible extension
  real_t beta = 0.0;  ///< C2 / (C1 + C2), in [0, 1]

  static MooneyRivlin from(const MaterialParams& m) { return {m.K, m.eps, m.mr_beta}; }

  static constexpr bool kUsesI2 = true;

  /// Regular-branch P = a F + b (B F) + c cof F (see header).
  CF_SIMD_INLINE StressCoefficients stress_coefficients(const RegularInvariants& k, real_t mu, real_t Ja) const {
    const real_t y2 = k.y * k.y, y3 = y2 * k.y;
    const real_t a1 = mu * (1.0 - beta) * y2, b2 = mu * beta * y2 * y2;
    return {a1 + b2 * k.I1, -b2, K * (Ja - 1.0) - (a1 * k.I1 + 2.0 * b2 * k.I2) * (1.0 / 3.0) * y3};
  }

  /// W_dev and its derivatives at s = (s1, s2, s3) with J = s1 s2 s3 > 0 (see header).
  struct DevAtS {
    real_t W;       ///< W_dev
    real_t d[3];    ///< dW_dev/ds_i
    real_t d1j[3];  ///< d2W_dev/ds1ds_j at indices 1, 2 (index 0 unused)
  };
  DevAtS deviatoric(real_t s1, real_t s2, real_t s3, real_t mu) const {
    const real_t s[3] = {s1, s2, s3};
    const real_t J = s1 * s2 * s3;
    const real_t q1 = portable_cbrt(J) * portable_cbrt(J), q2 = q1 * q1;  // J^{2/3}, J^{4/3}
    const real_t S1 = s1 * s1 + s2 * s2 + s3 * s3;
    const real_t S2 = s1 * s1 * s2 * s2 + s2 * s2 * s3 * s3 + s1 * s1 * s3 * s3;
    const real_t w1 = 0.5 * mu * (1.0 - beta), w2 = 0.5 * mu * beta;
    DevAtS r{};
    r.W = w1 * (S1 / q1 - 3.0) + w2 * (S2 / q2 - 3.0);
    for (int i = 0; i < 3; ++i) {
      const real_t g1 = 2 * s[i] - 2.0 / 3.0 * S1 / s[i];
      const real_t g2 = 2 * s[i] * (S1 - s[i] * s[i]) - 4.0 / 3.0 * S2 / s[i];
      r.d[i] = w1 * g1 / q1 + w2 * g2 / q2;
      if (i == 0) continue;
      const real_t h1 = -2.0 / (3.0 * s1) * g1 - 4.0 / 3.0 * s1 / s[i];
      const real_t h2 = -4.0 / (3.0 * s1) * g2 + 4 * s1 * s[i] - 8.0 / 3.0 * s1 * (S1 - s1 * s1) / s[i];
      r.d1j[i] = w1 * h1 / q1 + w2 * h2 / q2;
    }
    return r;
  }

  /// Extrapolated principal stresses P̂ (material.hpp); s(0) = s1 the smallest (signed).
  Vec3 principal_stress_extrapolated(const Vec3& s, real_t mu, real_t Ja) const {
    const real_t s1 = s(0), s2 = s(1), s3 = s(2);
    const DevAtS d = deviatoric(eps, s2, s3, mu);
    const real_t p = K * (Ja - 1.0);
    return Vec3(d.d[0] + p * s2 * s3, d.d[1] + d.d1j[1] * (s1 - eps) + p * s1 * s3,
                d.d[2] + d.d1j[2] * (s1 - eps) + p * s1 * s2);
  }

  Mat3 stress(const Mat3& F, real_t mu, real_t Ja, bool* used_inverted_branch = nullptr) const {
    return law_stress(*this, F, mu, Ja, used_inverted_branch);
  }

  /// W(F) in both branches (regular formula; in the inverted branch the linear extension of
  /// W_dev in s1 plus K/2 (J - 1)^2 with the signed J = s1 s2 s3).
  real_t energy(const Mat3& F, real_t mu) const {
    if (nh_regular_branch(F, eps)) {
      const real_t J = F.determinant();
      const Mat3 B = F * F.transpose();
      const real_t I1 = B.trace(), I2 = 0.5 * (I1 * I1 - (B * B).trace());
      const real_t q1 = portable_cbrt(J) * portable_cbrt(J);
      return 0.5 * mu * ((1.0 - beta) * (I1 / q1 - 3.0) + beta * (I2 / (q1 * q1) - 3.0)) + K / 2 * (J - 1) * (J - 1);
    }
    Mat3 U, V;
    Vec3 s;
    signed_svd(F, U, s, V);
    const DevAtS d = deviatoric(eps, s(1), s(2), mu);
    const real_t J = s(0) * s(1) * s(2);
    return d.W + d.d[0] * (s(0) - eps) + K / 2 * (J - 1) * (J - 1);
  }
};

}  // namespace cf
