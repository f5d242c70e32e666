// Validation (issue #3, label slow): a stiff growing layer on a soft slab wrinkles with the
// film-on-substrate wavelength (model.md §7)
//     lambda = 2 pi H (mu_c / (3 mu_s))^(1/3)        (= 9.386 H for mu_c / mu_s = 10).
//
// Setup (kernel level, no host/): a SolverMesh slab of Kuhn-split cubes (tests/kernels/fixtures.hpp)
//   x in [0, L], L = 6.25 lambda   the wrinkling direction
//   y in [0, W], W = h             one cube wide: a narrow strip (see "mirror constraint")
//   z in [0, D], D >= lambda       growing face z = D; layers of h = H/4 to depth 3 H, then graded
//                                  (ratio 1.35, at most 2 H thick); bottom z = 0 free
// depth = D - z, gr = 1, node normals +z, GrowthMode::Tangential, mu_gray = 1 (cortex),
// mu_white = 0.1, K = 5, H(t) = H = 1 (the length unit), alpha(t) = alpha1 t.
//
// Constraints. The solver has no Dirichlet or periodic boundaries; they are imposed here by
// projecting the state after every step (set_state; closest point in the kinetic metric
// sum_i Vn0_i |dx_i|^2, positions and velocities alike):
//   * Roller ends: the nodes of the faces x = 0 and x = L keep x = X (v_x = 0), y and z free.
//     This is a mirror-symmetry plane at each end: the slab is one cell of a periodic film on a
//     substrate that the film cannot stretch. Without it a free slab bends (one growing face)
//     or, with two growing faces, the substrate near the surface is stretched by the film
//     (measured, L = 6 lambda, 2 D = 4 lambda: onset only at alpha = 0.27, surface stretched
//     by 18 % at alpha = 0.39, and a localised, not periodic, pattern). The ends also stop the
//     film's eccentric force from bending the slab. Price: every mode has a crest or a trough
//     at each end, lambda_n = 2 L / n; L = 6.25 lambda_issue is not a multiple of lambda_issue / 2
//     (n = 12: 1.042, n = 13: 0.962 lambda_issue), and the measured wavelength is a
//     power-weighted mean over n (below), not a single n.
//   * Mirror constraint: a strip one cube wide is a thin plate in y whose film could buckle
//     sideways (lateral bending stiffness ~ W^3) long before it wrinkles in z, and the Kuhn
//     split is not mirror-symmetric in y. The two nodes of each (i, k) column share x, z and
//     their velocities, and y0 + y1 = W, vy0 + vy1 = 0 (symmetry about y = W/2). The width is
//     left free, so this is a plane-STRESS model of the section (sigma_yy ~ 0 in a strip much
//     narrower than H); the film grows freely in y and is compressed only along x.
//
// Prediction. Linear stability of a film of thickness H on a deep substrate:
// lambda = 2 pi H (E_f / (3 E_s))^(1/3) with the moduli of the 2-D state: plane stress,
// E = 9 K mu / (3 K + mu) (2.8125 and 0.2980 here, ratio 9.44), gives 9.21 H; incompressible
// material (E ratio = mu ratio) gives the issue's 9.39 H. The test asserts the issue's 20 %
// band around 9.386 H and prints the plane-stress value too. Critical mismatch (plane stress,
// small strain) 1/4 (3 E_s / E_f)^(2/3) = 0.117.
//
// Configuration. With roller ends the mean stretch dx/dX of the slab is exactly 1, so the
// wavelength in reference x (used: uniform samples) is also the wavelength in current x.
//
// Run and measurement. Growth ramps at alpha1 = 0.005 per time unit and the run stops as
// soon as the rms of the surface height reaches 0.1 H (early post-buckling, before the
// secondary (period-doubling) bifurcations that a modulus ratio of 10 reaches soon after
// onset; Budday et al. 2015). Instability seed: the rest z of the surface nodes is offset by a
// cosine series over every grid mode n = 1..nx with equal amplitude and fixed-seed random
// signs, rms 0.01 H: a flat spectrum, so no wavelength is preferred, and unlike white noise
// no mode starts ahead by a random amplitude factor (with uniform white noise the arg max
// moved between n = 11 and 14 from seed to seed). Dominant wavelength: from the cosine
// transform A_n of the surface height (mean removed), i.e. the DFT of its even extension over
// 2 L, which is exactly periodic because of the mirror ends; lambda = 2 L / n_mean with the
// power-weighted mean n over wavelengths lambda/2.5 .. 2.5 lambda (the arg max is printed too).
// Sensitivity (measured, docs/solver.md, "Wrinkling-wavelength test"): slower ramps give longer
// wavelengths (quasi-static limit: the critical mode; a fast ramp overshoots and the faster
// growing shorter modes win), finer meshes shorter ones (coarse linear tets are too stiff in
// bending); every variant tried stayed within -9 % .. +6 % of lambda_issue.
// Deterministic: fixed seed (mt19937 is specified bit for bit), thread-count-independent scatter.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "kernels/fixtures.hpp"
#include "kernels/solver.hpp"

namespace cf {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct WrinkleSetup {
  double H = 1.0;  ///< cortex thickness, the length unit
  double mu_gray = 1.0, mu_white = 0.1;
  double h = 0.25;                 ///< element size in x, y and in the fine z layers (H / 4)
  double length_in_lambda = 6.25;  ///< L / lambda_issue
  double fine_depth = 3.0;         ///< depth (H) of the uniform h layers below the face
  double grade = 1.35;             ///< layer thickness ratio below the fine layers
  double max_layer = 2.0;          ///< thickest layer (H)
  double thickness = 9.4;          ///< minimum D (H); the layer stack stops at the first >= D
  double imperfection = 0.01;      ///< rms (H) of the flat-spectrum rest-z offset of surface nodes
  unsigned seed = 20261213;
  double alpha_rate = 0.005;  ///< alpha1 (per time unit)
  double alpha_max = 0.4;     ///< give up (the test fails) if no wrinkles by this alpha
  double rho = 0.01;
  double gamma = 0.01;       ///< damping coefficient (force -gamma Vn0 v)
  double dt_over_cfl = 0.4;  ///< dt = this x stable_step().dt_cfl
  int check_every = 50;      ///< steps between amplitude checks
  double stop_rms = 0.1;     ///< stop when the rms surface height (H) reaches this
  double onset_rms = 0.03;   ///< "onset": rms first >= this (3 x the seed's rms)
};

/// lambda = 2 pi H (mu_c / (3 mu_s))^(1/3) (issue #3, incompressible moduli).
double lambda_issue(const WrinkleSetup& s) { return 2 * kPi * s.H * std::cbrt(s.mu_gray / (3 * s.mu_white)); }

/// The same with the plane-stress Young's moduli E = 9 K mu / (3 K + mu).
double lambda_plane_stress(const WrinkleSetup& s, double K) {
  const double Ef = 9 * K * s.mu_gray / (3 * K + s.mu_gray), Es = 9 * K * s.mu_white / (3 * K + s.mu_white);
  return 2 * kPi * s.H * std::cbrt(Ef / (3 * Es));
}

/// The slab and its grid: node (i, j, k) = (k (ny + 1) + j)(nx + 1) + i with ny = 1; k = nz
/// is the growing face.
struct Slab {
  SolverMesh mesh;
  int nx = 0, nz = 0;
  double L = 0, W = 0, D = 0;
  index_t id(int i, int j, int k) const { return static_cast<index_t>((k * 2 + j) * (nx + 1) + i); }
};

Slab make_slab(const WrinkleSetup& s) {
  Slab sl;
  sl.nx = static_cast<int>(std::lround(s.length_in_lambda * lambda_issue(s) / s.h));
  sl.L = sl.nx * s.h;
  sl.W = s.h;
  // layer thicknesses from the face downwards
  std::vector<double> t;
  double depth = 0;
  const int nfine = static_cast<int>(std::lround(s.fine_depth / s.h));
  for (int k = 0; k < nfine; ++k) {
    t.push_back(s.h);
    depth += s.h;
  }
  double th = s.h;
  while (depth < s.thickness - 1e-12) {
    th = std::min(th * s.grade, s.max_layer);
    t.push_back(th);
    depth += th;
  }
  sl.D = depth;
  sl.nz = static_cast<int>(t.size());
  std::vector<double> zk(static_cast<size_t>(sl.nz) + 1);  // z of node layer k
  double c = 0;
  for (int k = 0; k <= sl.nz; ++k) {
    zk[static_cast<size_t>(sl.nz - k)] = k == sl.nz ? 0.0 : sl.D - c;
    if (k < sl.nz) c += t[static_cast<size_t>(k)];
  }
  // unit-thickness box, then the monotone per-layer z map (each cube is scaled affinely in z,
  // so every Kuhn tet keeps its positive orientation)
  sl.mesh = test::make_box(sl.nx, 1, sl.nz, sl.L, sl.W, 1.0);
  SolverMesh& m = sl.mesh;
  // seed: flat-spectrum cosine series with random signs (see the file comment), rms ~ imperfection
  std::mt19937 rng(s.seed);
  std::vector<double> dz(static_cast<size_t>(sl.nx) + 1, 0.0);
  const double scale = s.imperfection * s.H / std::sqrt(0.5 * sl.nx);
  for (int q = 1; q <= sl.nx; ++q) {
    const double sign = (rng() >> 31) != 0 ? -1.0 : 1.0;  // top bit of a 32-bit mt19937 draw
    for (int i = 0; i <= sl.nx; ++i) dz[static_cast<size_t>(i)] += scale * sign * std::cos(q * kPi * i / sl.nx);
  }
  for (int k = 0; k <= sl.nz; ++k)
    for (int j = 0; j <= 1; ++j)
      for (int i = 0; i <= sl.nx; ++i) {
        const size_t n = static_cast<size_t>(sl.id(i, j, k));
        const double z = zk[static_cast<size_t>(k)];
        m.depth[n] = sl.D - z;  // unperturbed
        // same offset at j = 0 and 1: mirror-symmetric
        m.x0[3 * n + 2] = k == sl.nz ? z + dz[static_cast<size_t>(i)] : z;
        m.node_normal[3 * n] = 0.0;
        m.node_normal[3 * n + 1] = 0.0;
        m.node_normal[3 * n + 2] = 1.0;
      }
  m.gr.assign(m.x0.size() / 3, 1.0);
  return sl;
}

SolverParams wrinkle_params(const WrinkleSetup& s) {
  SolverParams p;
  p.mu_gray = s.mu_gray;
  p.mu_white = s.mu_white;
  p.rho = s.rho;
  p.gamma = s.gamma;
  p.a = s.h;
  p.growth.alpha0 = 0.0;
  p.growth.alpha1 = s.alpha_rate;
  p.growth.H0 = s.H;
  p.growth.H1 = 0.0;
  p.growth_mode = GrowthMode::Tangential;
  p.contact.enabled = false;  // wrinkles of rms 0.1 H are far from self-contact
  return p;
}

/// Projects x, v (#N x 3) onto the constrained states (file comment): roller ends, then the
/// mirror symmetry about y = W/2; closest point in the metric sum_i m_i |dx_i|^2, m = Vn0 (#N).
void project_constraints(const Slab& sl, const std::vector<real_t>& m, std::vector<real_t>& x, std::vector<real_t>& v) {
  const std::vector<real_t>& X = sl.mesh.x0;
  for (int k = 0; k <= sl.nz; ++k)
    for (int j = 0; j <= 1; ++j)
      for (int i : {0, sl.nx}) {
        const size_t n = static_cast<size_t>(sl.id(i, j, k));
        x[3 * n] = X[3 * n];
        v[3 * n] = 0.0;
      }
  for (int k = 0; k <= sl.nz; ++k)
    for (int i = 0; i <= sl.nx; ++i) {
      const size_t a = static_cast<size_t>(sl.id(i, 0, k)), b = static_cast<size_t>(sl.id(i, 1, k));
      const double wa = m[a] / (m[a] + m[b]), wb = m[b] / (m[a] + m[b]);
      for (size_t d : {size_t{0}, size_t{2}}) {  // x_a = x_b, v_a = v_b: mass-weighted mean
        const double xm = wa * x[3 * a + d] + wb * x[3 * b + d], vm = wa * v[3 * a + d] + wb * v[3 * b + d];
        x[3 * a + d] = x[3 * b + d] = xm;
        v[3 * a + d] = v[3 * b + d] = vm;
      }
      // y_a + y_b = W, vy_a + vy_b = 0: the residual r goes dy_a = r m_b/(m_a+m_b), dy_b = r m_a/(m_a+m_b)
      const double r = sl.W - x[3 * a + 1] - x[3 * b + 1], rv = -(v[3 * a + 1] + v[3 * b + 1]);
      x[3 * a + 1] += r * wb;
      x[3 * b + 1] += r * wa;
      v[3 * a + 1] += rv * wb;
      v[3 * b + 1] += rv * wa;
    }
}

struct SurfaceSpectrum {
  double rms = 0;  ///< rms surface height about its mean (H)
  /// Dominant wavelength 2 L / n_mean, n_mean = sum n A_n^2 / sum A_n^2 over the search band
  /// (the power-weighted mean wavenumber: at this early stage the wrinkles are a band of
  /// near-equal modes around the peak, whose arg max alone jumps between neighbours).
  double lambda = 0;
  double lambda_peak = 0;         ///< 2 L / n_peak (arg max of A_n^2 in the band)
  int n_peak = 0;                 ///< half-wavelengths in L of the largest coefficient
  double band_share = 0;          ///< sum over the band / sum over all n >= 1 of A_n^2
  std::vector<double> X, height;  ///< #nx+1 samples: reference x, height about the mean
};

/// Spectrum of the growing face (j = 0 nodes). With `with_spectrum` false only rms is filled.
SurfaceSpectrum surface_spectrum(const Slab& sl, const std::vector<real_t>& x, double lambda0, bool with_spectrum) {
  SurfaceSpectrum r;
  const int n = sl.nx + 1;
  std::vector<double> X(static_cast<size_t>(n)), hgt(static_cast<size_t>(n));
  double mean = 0;
  for (int i = 0; i < n; ++i) {
    const size_t q = static_cast<size_t>(sl.id(i, 0, sl.nz));
    X[static_cast<size_t>(i)] = sl.mesh.x0[3 * q];
    hgt[static_cast<size_t>(i)] = x[3 * q + 2];
    mean += x[3 * q + 2] / n;
  }
  double ss = 0;
  for (auto& v : hgt) {
    v -= mean;
    ss += v * v;
  }
  r.rms = std::sqrt(ss / n);
  if (!with_spectrum) return r;
  // cosine transform A_m = sum_i c_i h_i cos(m pi X_i / L), trapezoid weights c (exact DCT-I of
  // the even extension; a plain O(n^2) loop: n ~ 200, and no FFT library is linked to kernels)
  const int mmax = sl.nx;
  std::vector<double> A2(static_cast<size_t>(mmax) + 1, 0.0);
  double total = 0;
  for (int mm = 1; mm <= mmax; ++mm) {
    double a = 0;
    for (int i = 0; i < n; ++i) {
      const double ci = (i == 0 || i == n - 1) ? 0.5 : 1.0;
      a += ci * hgt[static_cast<size_t>(i)] * std::cos(mm * kPi * X[static_cast<size_t>(i)] / sl.L);
    }
    A2[static_cast<size_t>(mm)] = a * a;
    total += a * a;
  }
  const int mlo = std::max(1, static_cast<int>(std::ceil(2 * sl.L / (2.5 * lambda0))));
  const int mhi = std::min(mmax, static_cast<int>(std::floor(2 * sl.L / (lambda0 / 2.5))));
  double band = 0, nsum = 0;
  for (int mm = mlo; mm <= mhi; ++mm) {
    const double a2 = A2[static_cast<size_t>(mm)];
    if (a2 > A2[static_cast<size_t>(r.n_peak)]) r.n_peak = mm;
    band += a2;
    nsum += mm * a2;
  }
  r.lambda_peak = r.n_peak > 0 ? 2 * sl.L / r.n_peak : 0.0;
  r.lambda = band > 0 ? 2 * sl.L / (nsum / band) : 0.0;
  r.band_share = total > 0 ? band / total : 0.0;
  r.X = std::move(X);
  r.height = std::move(hgt);
  return r;
}

struct WrinkleResult {
  SurfaceSpectrum top;
  double alpha_onset = 0;  ///< alpha when the rms first reached onset_rms
  double alpha_end = 0;
  bool wrinkled = false, blew_up = false;
  std::int64_t steps = 0;
  index_t tets = 0, nodes = 0, max_inverted = 0;
  double dt = 0, wall = 0;
  double film_thickness = 0;  ///< mean current distance surface node - node at depth H (H)
};

WrinkleResult run_wrinkle(const WrinkleSetup& s) {
  const auto t0 = std::chrono::steady_clock::now();
  const Slab sl = make_slab(s);
  SolverParams p = wrinkle_params(s);
  WrinkleResult res;
  {
    const GrowthSolver probe(sl.mesh, p);
    p.dt = s.dt_over_cfl * probe.stable_step().dt_cfl;
  }
  GrowthSolver solver(sl.mesh, p);
  res.tets = solver.num_tets();
  res.nodes = solver.num_nodes();
  res.dt = solver.dt();
  const double lam = lambda_issue(s);
  const auto steps_max = static_cast<std::int64_t>(std::ceil(s.alpha_max / s.alpha_rate / solver.dt()));
  std::vector<real_t> x, v;
  while (solver.step_count() < steps_max) {
    if (solver.step(1) != 1) {
      res.blew_up = true;
      break;
    }
    res.max_inverted = std::max(res.max_inverted, solver.stats().inverted);
    x = solver.x();
    v = solver.v();
    project_constraints(sl, solver.nodal_volume0(), x, v);
    solver.set_state(x, v, solver.time(), solver.step_count());
    if (solver.step_count() % s.check_every != 0) continue;
    const double rms = surface_spectrum(sl, solver.x(), lam, false).rms;
    if (res.alpha_onset == 0 && rms >= s.onset_rms) res.alpha_onset = p.growth.alpha(solver.time());
    if (rms >= s.stop_rms) {
      res.wrinkled = true;
      break;
    }
  }
  res.steps = solver.step_count();
  res.alpha_end = p.growth.alpha(solver.time());
  res.top = surface_spectrum(sl, solver.x(), lam, true);
  const int kH = sl.nz - static_cast<int>(std::lround(s.H / s.h));
  double th = 0;
  for (int i = 0; i <= sl.nx; ++i) {
    const size_t a = static_cast<size_t>(sl.id(i, 0, sl.nz)), b = static_cast<size_t>(sl.id(i, 0, kH));
    const Vec3 d(solver.x()[3 * a] - solver.x()[3 * b], solver.x()[3 * a + 1] - solver.x()[3 * b + 1],
                 solver.x()[3 * a + 2] - solver.x()[3 * b + 2]);
    th += d.norm() / (sl.nx + 1);
  }
  res.film_thickness = th;
  res.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

void print_result(const char* tag, const WrinkleSetup& s, const Slab& sl, const WrinkleResult& r) {
  std::printf(
      "RESULT %s: L %.3f D %.3f h %.4f tets %d nodes %d dt %.4g steps %lld | alpha onset %.4f end %.4f "
      "wrinkled %d blew_up %d max_inverted %d | lambda predicted %.4f (issue), %.4f (plane stress) | "
      "measured %.4f (peak n = %d: %.4f; band share %.3f) rms %.4f | film thickness %.4f H | "
      "wall %.1f s\n",
      tag, sl.L, sl.D, s.h, r.tets, r.nodes, r.dt, static_cast<long long>(r.steps), r.alpha_onset, r.alpha_end,
      r.wrinkled, r.blew_up, r.max_inverted, lambda_issue(s), lambda_plane_stress(s, NeoHookean{}.K), r.top.lambda,
      r.top.n_peak, r.top.lambda_peak, r.top.band_share, r.top.rms, r.film_thickness, r.wall);
  std::fflush(stdout);
}

TEST(WrinkleSlow, StiffGrowingLayerWrinklesAtFilmSubstrateWavelength) {
  const WrinkleSetup s;
  const WrinkleResult r = run_wrinkle(s);
  print_result("WrinkleSlow", s, make_slab(s), r);
  ASSERT_FALSE(r.blew_up);
  ASSERT_TRUE(r.wrinkled) << "no wrinkles (rms " << r.top.rms << " H) by alpha " << r.alpha_end;
  const double lam = lambda_issue(s);
  EXPECT_NEAR(r.top.lambda / lam, 1.0, 0.2) << "lambda " << r.top.lambda << " vs " << lam;
  // wrinkled past a critical mismatch, not from the seed
  EXPECT_GT(r.alpha_onset, 0.05);
}

}  // namespace
}  // namespace cf
