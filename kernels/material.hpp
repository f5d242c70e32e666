#pragma once
// What every material law of the solver shares: the contract a law struct fulfils, the branch
// test and signed SVD of the invertible-FEM extension, the two-phase shear modulus, and the
// law selection of SolverParams. A law is a small struct of plain inline scalar functions that
// knows no mesh (MFEM hooke's material_type habit); the element kernels take it as a template
// parameter. Adding a law = one header with one struct (like neo_hookean.hpp), one entry in
// MaterialLaw / kMaterialLaws below and in with_material_law(), one test file.
//
// Conventions: F is the 3x3 deformation gradient (Eigen column-major Matrix3d; the scalar
// interface uses row-major F[3 r + c]), J = det F, B = F F^T, cof F = J F^{-T}. Every law has
// the split W(F) = W_dev(F) + K/2 (J - 1)^2 (energy per unit grown reference volume) and the
// first Piola stress P = dW/dF; in the solver the pressure K (J - 1) uses the nodally averaged
// Ja instead of J (anti-locking), and elastic_energy() sums the volumetric part at the nodes.
//
// Every isotropic law's regular-branch stress has the form (Cayley-Hamilton, with
// B F^{-T} = F, B^2 F^{-T} = B F, J F^{-T} = cof F)
//     P = a F + b (B F) + c cof F,
// so a law gives three scalars from the invariants y = J^{-1/3}, I1 = tr B, I2 = (I1^2 - tr B^2)/2
// and the kernel assembles P. A law L provides
//   real_t K, eps                   bulk modulus; singular-value threshold of the extension
//   static constexpr bool kUsesI2   whether a, b, c need I2 (false: b = 0, and the kernel forms
//                                   neither I2 nor B F)
//   static L from(const MaterialParams&)
//   StressCoefficients stress_coefficients(const RegularInvariants& k, real_t mu, real_t Ja) const
//       regular branch (lambda_min(B) > eps^2, J > 0) from scalars only: it runs inside the
//       `omp simd` loop of the force kernel, so no branches, no library calls, no arrays
//       (GCC vectorises the loop only when everything in it stays in scalars);
//   Vec3 principal_stress_extrapolated(const Vec3& s, real_t mu, real_t Ja) const
//       inverted branch: F = U diag(s) V^T (signed_svd), s(0) = s1 the smallest (signed); the
//       deviatoric energy is extended linearly in s1 below eps,
//         W_dev(s) = W_dev(eps, s2, s3) + dW_dev/ds1(eps, s2, s3) (s1 - eps),
//       so P̂1 = dW_dev/ds1 + p s2 s3, P̂2 = dW_dev/ds2 + d2W_dev/ds1ds2 (s1 - eps) + p s1 s3,
//       P̂3 likewise, p = K (Ja - 1), all derivatives at (eps, s2, s3); P = U diag(P̂) V^T;
//   real_t energy(const Mat3& F, real_t mu) const
//       W(F) in both branches, consistent with the stress when Ja = J (tests: finite
//       differences).
// Registering a law: its header, an entry in MaterialLaw and kMaterialLaws, a case in
// with_material_law (laws.hpp), an explicit instantiation in inverted_branch.cpp, a test file.
// The Eigen-level stress functions below (law_stress_regular, law_stress_inverted,
// law_stress) are written once for every law on top of these.
#include <Eigen/Dense>  // Core, LU (determinant, inverse), SVD, Geometry (cross)
#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "kernels/portable_math.hpp"
#include "kernels/types.hpp"

namespace cf {

using Mat3 = Eigen::Matrix<real_t, 3, 3>;
using Vec3 = Eigen::Matrix<real_t, 3, 1>;

/// Which law the solver uses (SolverParams::law.kind, config key mechanics.law).
enum class MaterialLaw { NeoHookean, MooneyRivlin };

/// Name of each law as written in configs ("neo-hookean", "mooney-rivlin").
inline constexpr std::array<std::pair<MaterialLaw, const char*>, 2> kMaterialLaws{
    {{MaterialLaw::NeoHookean, "neo-hookean"}, {MaterialLaw::MooneyRivlin, "mooney-rivlin"}}};

inline const char* material_law_name(MaterialLaw l) {
  for (const auto& [v, name] : kMaterialLaws)
    if (v == l) return name;
  return "?";
}
/// Parses a name of kMaterialLaws; returns false if unknown.
inline bool parse_material_law(const std::string& s, MaterialLaw* out) {
  for (const auto& [v, name] : kMaterialLaws)
    if (s == name) {
      *out = v;
      return true;
    }
  return false;
}

/// Parameters of the material law (the shear moduli mu_gray / mu_white of SolverParams are
/// common to every law: they set mu(gm), see ShearModulus).
struct MaterialParams {
  MaterialLaw kind = MaterialLaw::NeoHookean;
  real_t K = 5.0;    ///< bulk modulus (normalised units)
  real_t eps = 0.1;  ///< singular-value threshold of the invertible extension
  /// Mooney-Rivlin only: fraction beta = C2 / (C1 + C2) of the shear modulus carried by the
  /// second invariant, in [0, 1] (0: neo-Hookean). See mooney_rivlin.hpp.
  real_t mr_beta = 0.0;
};

/// Shear modulus of an element from its cortex indicator gm in [0, 1] (model.md §4):
/// mu(gm) = mu_white + (mu_gray - mu_white) gm.
struct ShearModulus {
  real_t gray = 1.0, white = 1.167;
  CF_SIMD_INLINE real_t operator()(real_t gm) const { return white + (gray - white) * gm; }
};

/// Invariants of one tet in the regular branch, as the force kernel has them.
struct RegularInvariants {
  real_t y;   ///< J^{-1/3}
  real_t I1;  ///< tr B = |F|^2
  real_t I2;  ///< (I1^2 - tr B^2) / 2; formed only for laws with kUsesI2
};

/// The regular-branch stress P = a F + b (B F) + c cof F.
struct StressCoefficients {
  real_t a, b, c;
};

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
/// The same test, written out on scalars, is used inside the vectorised element kernel; it
/// belongs to the invertible extension, not to one law.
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

/// Regular-branch P of `law` for an Eigen F (the coefficients the kernel uses, assembled
/// with Eigen).
template <class Law>
Mat3 law_stress_regular(const Law& law, const Mat3& F, real_t mu, real_t Ja) {
  const Mat3 B = F * F.transpose();
  const real_t I1 = B.trace();
  const RegularInvariants k{1.0 / portable_cbrt(F.determinant()), I1, 0.5 * (I1 * I1 - (B * B).trace())};
  const StressCoefficients s = law.stress_coefficients(k, mu, Ja);
  return s.a * F + s.b * (B * F) + s.c * cofactor(F);
}

/// Inverted/degenerate-branch P of `law` via the signed SVD.
template <class Law>
Mat3 law_stress_inverted(const Law& law, const Mat3& F, real_t mu, real_t Ja) {
  Mat3 U, V;
  Vec3 s;
  signed_svd(F, U, s, V);
  const Vec3 Ph = law.principal_stress_extrapolated(s, mu, Ja);
  return U * Ph.asDiagonal() * V.transpose();
}

/// P with branch selection; `used_inverted_branch` reports which branch ran.
template <class Law>
Mat3 law_stress(const Law& law, const Mat3& F, real_t mu, real_t Ja, bool* used_inverted_branch = nullptr) {
  const bool reg = nh_regular_branch(F, law.eps);
  if (used_inverted_branch) *used_inverted_branch = !reg;
  return reg ? law_stress_regular(law, F, mu, Ja) : law_stress_inverted(law, F, mu, Ja);
}

}  // namespace cf
