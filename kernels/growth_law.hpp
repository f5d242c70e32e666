#pragma once
// Growth law of model.md §3: cortex indicator, tangential growth factor, schedules and the
// optional non-growing core. Small structs that know no mesh.
//
//   alpha(t) = alpha0 + alpha1 t            (default 1.829 t: g^2 = 8 at t = 1; Tallinen 2016: 1.85 t)
//   H(t)     = H0 + H1 t                    (default 0.042 + 0.01 t; Tallinen: 0.084 - 0.042 t)
//   gm_e     = grbar_e / (1 + exp(sharpness (ybar_e / H(t) - 1)))       (sharpness 10)
//   g_e      = 1 + gm_e alpha(t);  G_e = g_e I + (1 - g_e) n_e n_e^T;  det G = g^2
//   G^-1     = (1/g) I + (1 - 1/g) n n^T
// Regional maps (growth.alpha_map / growth.H_map, host/sim/growth_maps.hpp) scale alpha(t) and
// H(t) per tet by s_alpha_e and s_H_e, the means of the node multipliers over the tet's 4 nodes:
//   gm_e = grbar_e / (1 + exp(sharpness ((ybar_e / s_H_e) / H(t) - 1)))
//   g_e  = 1 + gm_e (alpha(t) s_alpha_e)
// The solver folds s_H_e into its stored ybar_e once; only the alpha scaling is a per-step
// operation (factor_scaled). With s = 1 both are exact: bits as without a map.
// Lengths in normalised units (largest half-extent of the brain = 1); t dimensionless.
#include <Eigen/Dense>
#include <cmath>

#include "kernels/fast_math.hpp"
#include "kernels/types.hpp"

namespace cf {

/// Normal growth: Tangential (model.md: G = g I + (1-g) n n^T, det G = g^2) or Isotropic
/// (G = g I, det G = g^3; a test/verification mode).
enum class GrowthMode { Tangential, Isotropic };

struct GrowthLaw {
  real_t alpha0 = 0.0;
  real_t alpha1 = 1.829;
  real_t H0 = 0.042;
  real_t H1 = 0.01;
  real_t sharpness = 10.0;
  bool enabled = true;  ///< false: g = 1 everywhere (mechanics only)

  real_t alpha(real_t t) const { return enabled ? alpha0 + alpha1 * t : 0.0; }
  real_t H(real_t t) const { return H0 + H1 * t; }
};

/// Growth kinematics of one evaluation at time t, the same for every tet: the policy the
/// element kernels, the inverted branch and the energy call (plain inline scalar functions,
/// callable inside `omp simd` loops). The growth factor along n is g_n = 1 + iso (g - 1):
/// 1 (tangential) or g (isotropic), so one code path serves both modes.
struct GrowthKinematics {
  real_t alpha = 0;      ///< alpha(t)
  real_t Hinv = 1;       ///< 1 / H(t)
  real_t sharpness = 0;  ///< logistic sharpness of gm
  real_t iso = 0;        ///< 1: isotropic growth (G = g I), 0: tangential

  static GrowthKinematics at(const GrowthLaw& law, GrowthMode mode, real_t t) {
    return {law.alpha(t), 1.0 / law.H(t), law.sharpness, mode == GrowthMode::Isotropic ? 1.0 : 0.0};
  }
  /// Cortex indicator gm from the tet's mean depth and mean core mask.
  CF_SIMD_INLINE real_t cortex_indicator(real_t ybar, real_t grbar) const {
    return grbar / (1.0 + exp_vec(sharpness * (ybar * Hinv - 1.0)));
  }
  /// Tangential growth factor g = 1 + gm alpha(t).
  CF_SIMD_INLINE real_t factor(real_t gm) const { return 1.0 + gm * alpha; }
  /// g = 1 + gm (alpha(t) s) with the tet's alpha multiplier s (regional map); s = 1 gives
  /// factor(gm)'s bits (alpha * 1 = alpha exactly).
  CF_SIMD_INLINE real_t factor_scaled(real_t gm, real_t s) const { return 1.0 + gm * (alpha * s); }
  /// Growth factor along the normal, g_n.
  CF_SIMD_INLINE real_t normal_factor(real_t g) const { return 1.0 + iso * (g - 1.0); }
  /// det G = g^2 g_n (grown reference volume V0g = det G V0).
  CF_SIMD_INLINE static real_t volume_ratio(real_t g, real_t gn) { return g * g * gn; }
  /// s in G^-1 = I/g + s n n^T, s = 1/g_n - 1/g, from ig = 1/g without a division (g_n is g
  /// or 1: exact either way).
  CF_SIMD_INLINE real_t inverse_normal_coefficient(real_t ig) const { return (iso * ig + (1.0 - iso)) - ig; }
  /// G^-1 = (1/g) I + (1/g_n - 1/g) n n^T as a matrix (scalar paths: inverted branch, energy).
  Eigen::Matrix<real_t, 3, 3> inverse(const Eigen::Matrix<real_t, 3, 1>& n, real_t g) const {
    const real_t gn = normal_factor(g);
    return (1.0 / g) * Eigen::Matrix<real_t, 3, 3>::Identity() + (1.0 / gn - 1.0 / g) * n * n.transpose();
  }
};

/// Non-growing core (model.md §3): r = |((x + cx) sx, y, z + cz)| with the reference values
/// cx = 0.1, sx = 0.714, cz = -0.05; gr = 0 for r <= r_in, 1 for r >= r_out, linear between.
/// Disabled: gr = 1 everywhere.
struct CoreMask {
  bool enabled = true;
  real_t cx = 0.1, sx = 0.714, cz = -0.05;
  real_t r_in = 0.5, r_out = 0.6;

  real_t gr(real_t x, real_t y, real_t z) const {
    if (!enabled) return 1.0;
    const real_t X = (x + cx) * sx, Z = z + cz;
    const real_t r = std::sqrt(X * X + y * y + Z * Z);
    if (r <= r_in) return 0.0;
    if (r >= r_out) return 1.0;
    return (r - r_in) / (r_out - r_in);
  }
};

}  // namespace cf
