#pragma once
// Growth law of model.md §3: cortex indicator, tangential growth factor, schedules and the
// optional non-growing core. Small structs that know no mesh.
//
//   alpha(t) = alpha0 + alpha1 t            (default 1.829 t: g^2 = 8 at t = 1; Tallinen 2016: 1.85 t)
//   H(t)     = H0 + H1 t                    (default 0.042 + 0.01 t; Tallinen: 0.084 - 0.042 t)
//   gm_e     = grbar_e / (1 + exp(sharpness (ybar_e / H(t) - 1)))       (sharpness 10)
//   g_e      = 1 + gm_e alpha(t);  G_e = g_e I + (1 - g_e) n_e n_e^T;  det G = g^2
//   G^-1     = (1/g) I + (1 - 1/g) n n^T
// Lengths in normalised units (largest half-extent of the brain = 1); t dimensionless.
#include <cmath>

#include "kernels/types.hpp"

namespace cf {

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
