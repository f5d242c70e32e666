#pragma once
// Elementary functions that give the same bits on every platform (x86-64 with any ISA,
// aarch64): built from IEEE-754 + - * / and exact bit manipulation only, no libm. libm's
// results are not portable: glibc's cbrt, for one, gives other bits on aarch64 than on
// x86-64 (its aarch64 build contracts the polynomial into fused multiply-adds). The scalar
// paths of the solver (the inverted branch, the energies) use these instead of std::cbrt.
// Requires that the compiler does not contract a*b+c into FMA (the kernel builds: no FMA on
// baseline x86-64, -ffp-contract=off on aarch64 and in the AVX builds).
#include <cstdint>
#include <cstring>

#include "kernels/fast_math.hpp"  // as_bits, as_real
#include "kernels/types.hpp"

namespace cf {

namespace portable_detail {

/// a = hi + lo exactly, hi with at most 26 significant bits (Veltkamp splitting, |a| < 2^995).
inline void split(real_t a, real_t* hi, real_t* lo) {
  const real_t c = 134217729.0 * a;  // 2^27 + 1
  *hi = c - (c - a);
  *lo = a - *hi;
}

/// a b = p + e exactly (Dekker's product, no FMA; no overflow or underflow in range).
inline void two_prod(real_t a, real_t b, real_t* p, real_t* e) {
  real_t ah, al, bh, bl;
  split(a, &ah, &al);
  split(b, &bh, &bl);
  *p = a * b;
  *e = ((ah * bh - *p) + ah * bl + al * bh) + al * bl;
}

}  // namespace portable_detail

/// Cube root of a double, the same bits on every platform; cbrt(-x) = -cbrt(x), cbrt(+-0) = +-0,
/// cbrt(+-inf) = +-inf, NaN for NaN. Accuracy: within 1 ulp of the exact cube root (tested
/// against the long double cbrtl on 10^6 inputs over the whole exponent range: at most 1 ulp;
/// on x86-64 it differs from cbrtl rounded to double in about 2 of 10^4 inputs, where that
/// reference is itself rounded twice), exact on perfect cubes and powers of 8
/// (tests/kernels/test_portable_math.cpp).
/// Method: x = m 2^(3k) with m in [1, 8) from the exponent bits; cbrt(m) in [1, 2) from a
/// linear guess (error < 1.4 %) and four Newton steps y <- (2 y + m / y^2) / 3 (error
/// < 1e-15 relative); then one correction y + (m - y^3) / (3 y^2) with the residual m - y^3
/// formed exactly (Dekker products, Sterbenz subtraction), which leaves only the final
/// rounding; the result is scaled by 2^k exactly.
inline real_t portable_cbrt(real_t x) {
  using namespace portable_detail;
  std::uint64_t b = as_bits(x);
  const std::uint64_t sign = b & 0x8000000000000000ULL;
  b &= ~0x8000000000000000ULL;
  if (b == 0 || b >= 0x7FF0000000000000ULL) return x + x;  // +-0 (sign kept), +-inf, NaN
  int e = static_cast<int>(b >> 52);
  if (e == 0) {  // subnormal: scale by 2^54 exactly
    b = as_bits(as_real(b) * 18014398509481984.0);
    e = static_cast<int>(b >> 52) - 54;
  }
  e -= 1023;  // x = f 2^e, f in [1, 2)
  // e = 3 k + r with r in {0, 1, 2} (floor division for negative e)
  const int k = (e >= 0 ? e : e - 2) / 3;
  const int r = e - 3 * k;
  const real_t m = as_real((b & 0x000FFFFFFFFFFFFFULL) | (static_cast<std::uint64_t>(1023 + r) << 52));  // [1, 8)
  const real_t f = as_real((b & 0x000FFFFFFFFFFFFFULL) | 0x3FF0000000000000ULL);                         // [1, 2)
  // cbrt(f) ~ 0.74 + 0.26 f on [1, 2], times cbrt(2^r)
  constexpr real_t kCbrt2[3] = {1.0, 1.2599210498948731648, 1.5874010519681994748};
  real_t y = (0.74 + 0.26 * f) * kCbrt2[r];
  for (int i = 0; i < 4; ++i) y = (2.0 * y + m / (y * y)) * (1.0 / 3.0);
  // residual m - y^3 exactly up to ~2^-105 relative: y^2 = p + pe, p y = q + qe, pe y ~ s
  real_t p, pe, q, qe;
  two_prod(y, y, &p, &pe);
  two_prod(p, y, &q, &qe);
  const real_t s = pe * y;
  const real_t res = ((m - q) - qe) - s;  // m - q exact (Sterbenz: q within a factor 2 of m)
  y = y + res / (3.0 * p);
  // times 2^k (k in [-358, 341]: a normal power of two, the product is exact)
  const real_t scale = as_real(static_cast<std::uint64_t>(1023 + k) << 52);
  return as_real(as_bits(y * scale) | sign);
}

}  // namespace cf
