// Bodies of the batch element kernels (see elem_kernels.hpp). Included inside a namespace by
// solver.cpp, once per instruction-set build; no include guard on purpose. The namespace
// provides kernel_inv_cbrt(x) = x^-1/3 (inv_cbrt_vec or its conversion-free twin: same bits)
// and kVolumesGatherInSimdLoop: the volume kernel gathers the corners inside its simd loop
// (AVX2: GCC builds the vectors from scalar loads, measured faster) or into a local buffer
// first (baseline, AVX-512: as measured there; both give the same values).

/// Element volumes and growth, scattered to nodes:
///   vn[i]  += v_e / 4       (v_e = det A / 6, current volume)
///   vn0[i] += V0g_e / 4     (V0g = det G V0, det G = g^2 or g^3 when isotropic)
/// and g_e, gm_e written to E.g, E.gm.  x: #N x 3. The policy is taken by value: a local copy
/// cannot alias the arrays the loop writes. ScaledAlpha: g_e = 1 + gm_e alpha(t) s_e with the
/// regional multiplier s_e = E.alpha_scale[e]; false: E.alpha_scale is not read.
template <class Growth, ScatterMode M, bool ScaledAlpha = false>
inline void volumes_for_elem_batch(const ElemArrays& E, const real_t* x, index_t e0, index_t nb, const Growth growth,
                                   real_t* vn, real_t* vn0) {
  alignas(64) real_t X[12][kElemBatch];
  alignas(64) real_t ov[kElemBatch], ov0[kElemBatch];
  const index_t* tt = E.tets + 4 * static_cast<std::size_t>(e0);
  if constexpr (!kVolumesGatherInSimdLoop)
    for (index_t k = 0; k < nb; ++k)
      for (int a = 0; a < 4; ++a) {
        const real_t* xp = x + 3 * static_cast<std::size_t>(tt[4 * k + a]);
        X[3 * a][k] = xp[0];
        X[3 * a + 1][k] = xp[1];
        X[3 * a + 2][k] = xp[2];
      }
  const std::size_t o = static_cast<std::size_t>(e0);
  const real_t* v0 = E.v0 + o;
  const real_t* yb = E.ybar + o;
  const real_t* gb = E.grbar + o;
  real_t* gg = E.g + o;
  real_t* gmm = E.gm + o;
  const real_t* as = ScaledAlpha ? E.alpha_scale + o : nullptr;
#pragma omp simd
  for (index_t k = 0; k < nb; ++k) {
    real_t a00, a10, a20, a01, a11, a21, a02, a12, a22;
    if constexpr (kVolumesGatherInSimdLoop) {
      const index_t n0 = 3 * tt[4 * k], n1 = 3 * tt[4 * k + 1], n2 = 3 * tt[4 * k + 2], n3 = 3 * tt[4 * k + 3];
      a00 = x[n1] - x[n0], a10 = x[n1 + 1] - x[n0 + 1], a20 = x[n1 + 2] - x[n0 + 2];
      a01 = x[n2] - x[n0], a11 = x[n2 + 1] - x[n0 + 1], a21 = x[n2 + 2] - x[n0 + 2];
      a02 = x[n3] - x[n0], a12 = x[n3 + 1] - x[n0 + 1], a22 = x[n3 + 2] - x[n0 + 2];
    } else {
      a00 = X[3][k] - X[0][k], a10 = X[4][k] - X[1][k], a20 = X[5][k] - X[2][k];
      a01 = X[6][k] - X[0][k], a11 = X[7][k] - X[1][k], a21 = X[8][k] - X[2][k];
      a02 = X[9][k] - X[0][k], a12 = X[10][k] - X[1][k], a22 = X[11][k] - X[2][k];
    }
    const real_t det = a00 * (a11 * a22 - a12 * a21) - a01 * (a10 * a22 - a12 * a20) + a02 * (a10 * a21 - a11 * a20);
    const real_t gm = growth.cortex_indicator(yb[k], gb[k]);
    real_t g;
    if constexpr (ScaledAlpha)
      g = growth.factor_scaled(gm, as[k]);
    else
      g = growth.factor(gm);
    gg[k] = g;
    gmm[k] = gm;
    ov[k] = det * (1.0 / 24.0);
    ov0[k] = 0.25 * growth.volume_ratio(g, growth.normal_factor(g)) * v0[k];
  }
  for (index_t k = 0; k < nb; ++k)
    for (int a = 0; a < 4; ++a) {
      const std::size_t n = static_cast<std::size_t>(tt[4 * k + a]);
      if constexpr (M == ScatterMode::Atomic) {
#pragma omp atomic
        vn[n] += ov[k];
#pragma omp atomic
        vn0[n] += ov0[k];
      } else {
        vn[n] += ov[k];
        vn0[n] += ov0[k];
      }
    }
}

/// Scalar pass over the batch's flagged tets (flag[k] != 0): the invertible-FEM branch through
/// the SVD overwrites their lanes of out; counts them (*deg) and the inverted ones (*inv).
/// X: the batch's gathered corners, Ja: averaged J, Jk: det F.
template <class Law, class Growth>
inline void inverted_forces_for_flagged_elems(const ElemArrays& E, index_t e0, index_t nb,
                                              const real_t (&X)[12][kElemBatch], const real_t* Ja, const real_t* Jk,
                                              const real_t* flag, const Law& law, const ShearModulus& mu,
                                              const Growth& growth, real_t (&out)[12][kElemBatch], index_t* inv,
                                              index_t* deg) {
  const std::size_t T = E.T;
  for (index_t k = 0; k < nb; ++k) {
    if (flag[k] == 0.0) continue;
    ++*deg;
    if (Jk[k] <= 0) ++*inv;
    const std::size_t e = static_cast<std::size_t>(e0) + static_cast<std::size_t>(k);
    Mat3 A, Ai;
    for (int r = 0; r < 3; ++r)
      for (int j = 0; j < 3; ++j) A(r, j) = X[3 * (j + 1) + r][k] - X[r][k];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) Ai(r, c) = E.a0inv[static_cast<std::size_t>(3 * r + c) * T + e];
    const Vec3 n(E.nrm[e], E.nrm[T + e], E.nrm[2 * T + e]);
    real_t o12[12];
    inverted_forces_for_elem(law, mu, growth, A, Ai, n, E.g[e], E.gm[e], E.v0[e], Ja[k], o12);
    for (int c = 0; c < 12; ++c) out[c][k] = o12[c];
  }
}

/// Adds the batch's per-corner forces out[3 a + d][k] into f (#N x 3), tet by tet, corners
/// 0..3 in order.
template <ScatterMode M>
inline void scatter_forces_for_elem_batch(const index_t* tt, index_t nb, const real_t (&out)[12][kElemBatch],
                                          real_t* f) {
  for (index_t k = 0; k < nb; ++k)
    for (int a = 0; a < 4; ++a) {
      const std::size_t n = 3 * static_cast<std::size_t>(tt[4 * k + a]);
      for (int d = 0; d < 3; ++d) {
        if constexpr (M == ScatterMode::Atomic) {
#pragma omp atomic
          f[n + static_cast<std::size_t>(d)] += out[3 * a + d][k];
        } else {
          f[n + static_cast<std::size_t>(d)] += out[3 * a + d][k];
        }
      }
    }
}

/// Element forces, scattered to nodes: f[i] += force on node i (f = -dE/dx), #N x 3.
/// jn: nodal J (#N); Ja_e = mean over the 4 nodes. *inv += tets with det F <= 0, *deg += tets
/// in the SVD branch. The stress is the law's (regular branch: Law::stress_coefficients on the
/// lanes' scalars; flagged tets: inverted_forces_for_elem).
template <class Law, class Growth, ScatterMode M>
inline void forces_for_elem_batch(const ElemArrays& E, const real_t* x, const real_t* jn, index_t e0, index_t nb,
                                  const Law law, const ShearModulus mu, const Growth growth, real_t* f, index_t* inv,
                                  index_t* deg) {
  alignas(64) real_t X[12][kElemBatch];
  alignas(64) real_t Ja[kElemBatch], Jk[kElemBatch], flag[kElemBatch];
  alignas(64) real_t out[12][kElemBatch];
  const index_t* tt = E.tets + 4 * static_cast<std::size_t>(e0);
  const std::size_t T = E.T, o = static_cast<std::size_t>(e0);
  const real_t* ai0 = E.a0inv + o;
  const real_t* ai1 = E.a0inv + T + o;
  const real_t* ai2 = E.a0inv + 2 * T + o;
  const real_t* ai3 = E.a0inv + 3 * T + o;
  const real_t* ai4 = E.a0inv + 4 * T + o;
  const real_t* ai5 = E.a0inv + 5 * T + o;
  const real_t* ai6 = E.a0inv + 6 * T + o;
  const real_t* ai7 = E.a0inv + 7 * T + o;
  const real_t* ai8 = E.a0inv + 8 * T + o;
  const real_t* n0 = E.nrm + o;
  const real_t* n1 = E.nrm + T + o;
  const real_t* n2 = E.nrm + 2 * T + o;
  const real_t* v0 = E.v0 + o;
  const real_t* gg = E.g + o;
  const real_t* gmm = E.gm + o;
  const real_t e2 = law.eps * law.eps;
#pragma omp simd
  for (index_t k = 0; k < nb; ++k) {
    // gather inside the simd loop: GCC loads the corners straight into vector lanes instead of
    // storing them into X with scalar stores and reloading them as vectors (part of the -4 %
    // of docs/solver.md's knock-out table; the volume kernel measured no gain from it)
    real_t js = 0;
    for (int a = 0; a < 4; ++a) {
      const index_t n = tt[4 * k + a];
      X[3 * a][k] = x[3 * n];
      X[3 * a + 1][k] = x[3 * n + 1];
      X[3 * a + 2][k] = x[3 * n + 2];
      js += jn[n];
    }
    Ja[k] = 0.25 * js;
    // A = [x1-x0, x2-x0, x3-x0]
    const real_t A00 = X[3][k] - X[0][k], A10 = X[4][k] - X[1][k], A20 = X[5][k] - X[2][k];
    const real_t A01 = X[6][k] - X[0][k], A11 = X[7][k] - X[1][k], A21 = X[8][k] - X[2][k];
    const real_t A02 = X[9][k] - X[0][k], A12 = X[10][k] - X[1][k], A22 = X[11][k] - X[2][k];
    const real_t g = gg[k], ig = 1.0 / g, gn = growth.normal_factor(g);
    const real_t sn = growth.inverse_normal_coefficient(ig);  // G^-1 = I/g + sn n n^T
    const real_t nx = n0[k], ny = n1[k], nz = n2[k];
    const real_t i00 = ai0[k], i01 = ai1[k], i02 = ai2[k];
    const real_t i10 = ai3[k], i11 = ai4[k], i12 = ai5[k];
    const real_t i20 = ai6[k], i21 = ai7[k], i22 = ai8[k];
    // M = A0^-1 G^-1 = A0^-1 / g + sn (A0^-1 n) n^T  (= Ar^-1)
    const real_t w0 = sn * (i00 * nx + i01 * ny + i02 * nz);
    const real_t w1 = sn * (i10 * nx + i11 * ny + i12 * nz);
    const real_t w2 = sn * (i20 * nx + i21 * ny + i22 * nz);
    const real_t M00 = i00 * ig + w0 * nx, M01 = i01 * ig + w0 * ny, M02 = i02 * ig + w0 * nz;
    const real_t M10 = i10 * ig + w1 * nx, M11 = i11 * ig + w1 * ny, M12 = i12 * ig + w1 * nz;
    const real_t M20 = i20 * ig + w2 * nx, M21 = i21 * ig + w2 * ny, M22 = i22 * ig + w2 * nz;
    // F = A M
    const real_t F00 = A00 * M00 + A01 * M10 + A02 * M20, F01 = A00 * M01 + A01 * M11 + A02 * M21,
                 F02 = A00 * M02 + A01 * M12 + A02 * M22;
    const real_t F10 = A10 * M00 + A11 * M10 + A12 * M20, F11 = A10 * M01 + A11 * M11 + A12 * M21,
                 F12 = A10 * M02 + A11 * M12 + A12 * M22;
    const real_t F20 = A20 * M00 + A21 * M10 + A22 * M20, F21 = A20 * M01 + A21 * M11 + A22 * M21,
                 F22 = A20 * M02 + A21 * M12 + A22 * M22;
    // cof F (= J F^-T) and J = det F
    const real_t C00 = F11 * F22 - F12 * F21, C01 = F12 * F20 - F10 * F22, C02 = F10 * F21 - F11 * F20;
    const real_t C10 = F02 * F21 - F01 * F22, C11 = F00 * F22 - F02 * F20, C12 = F01 * F20 - F00 * F21;
    const real_t C20 = F01 * F12 - F02 * F11, C21 = F02 * F10 - F00 * F12, C22 = F00 * F11 - F01 * F10;
    const real_t J = F00 * C00 + F01 * C01 + F02 * C02;
    // B - eps^2 I with B = F F^T; regular branch iff its leading minors are > 0 and J > 0
    const real_t B00 = F00 * F00 + F01 * F01 + F02 * F02 - e2, B11 = F10 * F10 + F11 * F11 + F12 * F12 - e2,
                 B22 = F20 * F20 + F21 * F21 + F22 * F22 - e2;
    const real_t B01 = F00 * F10 + F01 * F11 + F02 * F12, B02 = F00 * F20 + F01 * F21 + F02 * F22,
                 B12 = F10 * F20 + F11 * F21 + F12 * F22;
    const real_t d2 = B00 * B11 - B01 * B01;
    const real_t d3 = B00 * (B11 * B22 - B12 * B12) - B01 * (B01 * B22 - B12 * B02) + B02 * (B01 * B12 - B11 * B02);
    const bool reg = (B00 > 0) & (d2 > 0) & (d3 > 0) & (J > 0);
    const real_t fr = reg ? 1.0 : 0.0;
    flag[k] = 1.0 - fr;
    Jk[k] = J;
    // J in the regular lanes, 1 in the flagged ones (keeps them finite). Arithmetic blend, not
    // a select: GCC does not if-convert a select that feeds the float->int conversions below.
    const real_t Js = fr * J + (1.0 - fr);
    const real_t trB = B00 + B11 + B22 + 3.0 * e2;
    RegularInvariants inv_k{kernel_inv_cbrt(Js), trB, 0.0};
    if constexpr (Law::kUsesI2) {
      const real_t b00 = B00 + e2, b11 = B11 + e2, b22 = B22 + e2;
      inv_k.I2 = 0.5 * (trB * trB - (b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * (B01 * B01 + B02 * B02 + B12 * B12)));
    }
    const StressCoefficients sc = law.stress_coefficients(inv_k, mu(gmm[k]), Ja[k]);
    const real_t ka = sc.a, kc = sc.c;
    real_t P00 = ka * F00 + kc * C00, P01 = ka * F01 + kc * C01, P02 = ka * F02 + kc * C02;
    real_t P10 = ka * F10 + kc * C10, P11 = ka * F11 + kc * C11, P12 = ka * F12 + kc * C12;
    real_t P20 = ka * F20 + kc * C20, P21 = ka * F21 + kc * C21, P22 = ka * F22 + kc * C22;
    if constexpr (Law::kUsesI2) {  // + b B F, B = F F^T (symmetric: B10 = B01, ...)
      const real_t kb = sc.b, b00 = B00 + e2, b11 = B11 + e2, b22 = B22 + e2;
      P00 += kb * (b00 * F00 + B01 * F10 + B02 * F20);
      P01 += kb * (b00 * F01 + B01 * F11 + B02 * F21);
      P02 += kb * (b00 * F02 + B01 * F12 + B02 * F22);
      P10 += kb * (B01 * F00 + b11 * F10 + B12 * F20);
      P11 += kb * (B01 * F01 + b11 * F11 + B12 * F21);
      P12 += kb * (B01 * F02 + b11 * F12 + B12 * F22);
      P20 += kb * (B02 * F00 + B12 * F10 + b22 * F20);
      P21 += kb * (B02 * F01 + B12 * F11 + b22 * F21);
      P22 += kb * (B02 * F02 + B12 * F12 + b22 * F22);
    }
    const real_t mV = -(growth.volume_ratio(g, gn) * v0[k]);  // -V0g
    // force on node j+1 = -V0g (P M^T) column j = -V0g sum_c P[r][c] M[j][c]
    const real_t f10 = mV * (P00 * M00 + P01 * M01 + P02 * M02), f11 = mV * (P10 * M00 + P11 * M01 + P12 * M02),
                 f12 = mV * (P20 * M00 + P21 * M01 + P22 * M02);
    const real_t f20 = mV * (P00 * M10 + P01 * M11 + P02 * M12), f21 = mV * (P10 * M10 + P11 * M11 + P12 * M12),
                 f22 = mV * (P20 * M10 + P21 * M11 + P22 * M12);
    const real_t f30 = mV * (P00 * M20 + P01 * M21 + P02 * M22), f31 = mV * (P10 * M20 + P11 * M21 + P12 * M22),
                 f32 = mV * (P20 * M20 + P21 * M21 + P22 * M22);
    out[0][k] = -(f10 + f20 + f30);
    out[1][k] = -(f11 + f21 + f31);
    out[2][k] = -(f12 + f22 + f32);
    out[3][k] = f10;
    out[4][k] = f11;
    out[5][k] = f12;
    out[6][k] = f20;
    out[7][k] = f21;
    out[8][k] = f22;
    out[9][k] = f30;
    out[10][k] = f31;
    out[11][k] = f32;
  }
  inverted_forces_for_flagged_elems(E, e0, nb, X, Ja, Jk, flag, law, mu, growth, out, inv, deg);
  scatter_forces_for_elem_batch<M>(tt, nb, out, f);
}

/// The kernels behind one signature each, for the step's per-evaluation function pointers:
/// the law is built from its parameters, the growth kinematics is GrowthKinematics.
template <ScatterMode M, bool ScaledAlpha = false>
void volumes_for_elem_batch_entry(const ElemArrays& E, const real_t* x, index_t e0, index_t nb, const ElemPhysics& ph,
                                  real_t* vn, real_t* vn0) {
  volumes_for_elem_batch<GrowthKinematics, M, ScaledAlpha>(E, x, e0, nb, ph.growth, vn, vn0);
}
template <class Law, ScatterMode M>
void forces_for_elem_batch_entry(const ElemArrays& E, const real_t* x, const real_t* jn, index_t e0, index_t nb,
                                 const ElemPhysics& ph, real_t* f, index_t* inv, index_t* deg) {
  forces_for_elem_batch<Law, GrowthKinematics, M>(E, x, jn, e0, nb, Law::from(ph.material), ph.mu, ph.growth, f, inv,
                                                  deg);
}
