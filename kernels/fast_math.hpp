#pragma once
// Branch-free elementary functions that GCC can vectorise inside `#pragma omp simd` loops.
// Why hand-rolled: glibc's vector math (libmvec) is only used under -ffast-math, which this
// project forbids (bitwise determinism, IEEE semantics), so std::exp / std::cbrt in a simd loop
// would block vectorisation of the whole element kernel. Both functions are deterministic
// (same bits for the same input on every thread and code path) and accurate to a few ulp,
// which is all the model needs: they enter only smooth constitutive/growth expressions.
#include <cstdint>
#include <cstring>

#include "kernels/types.hpp"

namespace cf {

/// exp(x) for x in [-700, 700] (clamped outside), relative error < 1e-15.
/// Cody-Waite reduction x = n ln2 + r, |r| <= ln2/2, degree-13 Taylor polynomial for e^r,
/// 2^n built from the exponent bits.
inline real_t exp_vec(real_t x) {
  x = x < -700.0 ? -700.0 : (x > 700.0 ? 700.0 : x);
  constexpr real_t kLog2e = 1.4426950408889634074;
  constexpr real_t kLn2Hi = 6.93147180369123816490e-01;
  constexpr real_t kLn2Lo = 1.90821492927058770002e-10;
  constexpr real_t kShift = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
  const real_t kd = x * kLog2e + kShift;
  const real_t nf = kd - kShift;
  const real_t r = (x - nf * kLn2Hi) - nf * kLn2Lo;
  real_t p = 1.0 / 6227020800.0;  // 1/13!
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // The low mantissa bits of kd hold n (two's complement); kShift's low 12 bits are 0, so
  // (bits(kd) + 1023) << 52 is the biased exponent of 2^n (n in [-1010, 1010]). Integer adds
  // and shifts only: vectorisable without AVX-512DQ conversions.
  std::uint64_t kbits;
  std::memcpy(&kbits, &kd, sizeof kbits);
  const std::uint64_t bits = (kbits + 1023) << 52;
  real_t scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return p * scale;
}

/// x^(-1/3) for finite x > 0 (normal range), relative error ~1 ulp.
/// Initial guess from the exponent bits (error < 10%), then 5 Newton steps on y^-3 = x,
/// y <- y (4 - x y^3) / 3, which converge quadratically and need no division.
inline real_t inv_cbrt_vec(real_t x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  // bits(x^-1/3) ~ 4/3 * bits(1.0) - bits(x)/3; the constant is 4/3 * 0x3FF0000000000000.
  // (the division by 3 goes through double so that AVX-512DQ can vectorise it; any guess
  // within 10% converges)
  // (signed conversions: bits of a positive double are < 2^63)
  bits = 0x553EF0FF289DD796ULL - static_cast<std::uint64_t>(static_cast<std::int64_t>(
                                     static_cast<real_t>(static_cast<std::int64_t>(bits)) * (1.0 / 3.0)));
  real_t y;
  std::memcpy(&y, &bits, sizeof y);
  constexpr real_t kThird = 1.0 / 3.0;
  // written out: an inner loop would stop the vectoriser ("control flow in loop")
  y = y * (4.0 - x * y * y * y) * kThird;
  y = y * (4.0 - x * y * y * y) * kThird;
  y = y * (4.0 - x * y * y * y) * kThird;
  y = y * (4.0 - x * y * y * y) * kThird;
  y = y * (4.0 - x * y * y * y) * kThird;
  return y;
}

}  // namespace cf
