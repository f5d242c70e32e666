#include "kernels/solver.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "kernels/elem_kernels.hpp"
#include "kernels/fast_math.hpp"

namespace cf {

namespace {
constexpr index_t kBatch = kElemBatch;
enum Mode : int { kDirect = kScatterDirect, kAtomic = kScatterAtomic, kThreadBuf = 2 };
bool cpu_has_avx512();
bool cpu_has_avx2();
}  // namespace

real_t SolverParams::time_step() const { return dt > 0 ? dt : dt_factor * a * std::sqrt(rho / law.K); }

GrowthSolver::GrowthSolver(const SolverMesh& m, const SolverParams& params) : p_(params) {
  nn_ = static_cast<index_t>(m.x0.size() / 3);
  nt_ = static_cast<index_t>(m.tets.size() / 4);
  const size_t N = static_cast<size_t>(nn_), T = static_cast<size_t>(nt_);
  if (m.x0.size() != 3 * N || m.tets.size() != 4 * T || nn_ == 0 || nt_ == 0)
    throw std::invalid_argument("solver mesh: x0 must be #N x 3 and tets #T x 4, both non-empty");
  if (m.depth.size() != N || m.gr.size() != N || m.node_normal.size() != 3 * N)
    throw std::invalid_argument("solver mesh: depth, gr (#N) and node_normal (#N x 3) must match the node count");
  for (index_t i : m.tets)
    if (i < 0 || i >= nn_)
      throw std::invalid_argument("solver mesh: tet node index out of range: " + std::to_string(i));
  if (!(p_.rho > 0) || !(p_.law.K > 0) || !(p_.a > 0) || !(p_.law.eps > 0) || p_.gamma < 0)
    throw std::invalid_argument("solver parameters: rho, K, a, eps must be > 0 and gamma >= 0");

  switch (p_.scatter) {
    case ScatterVariant::BlockColoured:
      sched_ = build_block_colour_schedule_for_elems(m.tets, nn_, p_.block_size);
      break;
    case ScatterVariant::ElementColoured:
      sched_ = build_elem_colour_schedule_for_elems(m.tets, nn_, p_.chunk);
      break;
    default:
      sched_ = build_uncoloured_schedule_for_elems(nt_, p_.block_size);
      break;
  }

  tets_.resize(4 * T);
  a0inv_.resize(9 * T);
  v0_.resize(T);
  nrm_.resize(3 * T);
  ybar_.resize(T);
  grbar_.resize(T);
  g_.assign(T, 1.0);
  gm_.assign(T, 0.0);
  for (size_t k = 0; k < T; ++k) {
    const size_t e = static_cast<size_t>(sched_.perm[k]);
    Vec3 X[4], nsum = Vec3::Zero(), nfirst = Vec3::Zero();
    real_t ysum = 0, gsum = 0;
    for (int a = 0; a < 4; ++a) {
      const index_t n = m.tets[4 * e + static_cast<size_t>(a)];
      tets_[4 * k + static_cast<size_t>(a)] = n;
      X[a] = Vec3(m.x0[3 * static_cast<size_t>(n)], m.x0[3 * static_cast<size_t>(n) + 1],
                  m.x0[3 * static_cast<size_t>(n) + 2]);
      const Vec3 nn(m.node_normal[3 * static_cast<size_t>(n)], m.node_normal[3 * static_cast<size_t>(n) + 1],
                    m.node_normal[3 * static_cast<size_t>(n) + 2]);
      if (nfirst.squaredNorm() == 0) nfirst = nn;
      nsum += nn;
      ysum += m.depth[static_cast<size_t>(n)];
      gsum += m.gr[static_cast<size_t>(n)];
    }
    Mat3 A0;
    A0.col(0) = X[1] - X[0];
    A0.col(1) = X[2] - X[0];
    A0.col(2) = X[3] - X[0];
    const real_t det = A0.determinant();
    if (!(det > 0))
      throw std::invalid_argument("solver mesh: tet " + std::to_string(e) +
                                  " has non-positive volume; validate and reorient the mesh first");
    const Mat3 Ai = A0.inverse();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) a0inv_[static_cast<size_t>(3 * r + c) * T + k] = Ai(r, c);
    v0_[k] = det / 6.0;
    Vec3 n = nsum.norm() > 1e-12 ? nsum.normalized() : nfirst;
    if (n.squaredNorm() == 0) n = Vec3(0, 0, 1);  // all four normals zero: no surface info (documented)
    n.normalize();
    for (int c = 0; c < 3; ++c) nrm_[static_cast<size_t>(c) * T + k] = n(c);
    ybar_[k] = ysum / 4;
    grbar_[k] = gsum / 4;
  }

  x_ = m.x0;
  v_.assign(3 * N, 0.0);
  for (int b = 0; b < 2; ++b) {
    f_[b].assign(3 * N, 0.0);
    vn_[b].assign(N, 0.0);
    vn0_[b].assign(N, 0.0);
  }
  cur_ = 0;
  next_zeroed_ = true;
  jn_.assign(N, 1.0);
  gr_ = m.gr;
  blk_inv_.assign(static_cast<size_t>(sched_.num_blocks()), 0);
  blk_deg_.assign(static_cast<size_t>(sched_.num_blocks()), 0);
  dt_ = p_.time_step();
  isa_ = p_.allow_avx512 && cpu_has_avx512() ? 2 : p_.allow_avx2 && cpu_has_avx2() ? 1 : 0;
  if (p_.contact.enabled && !m.surf_to_node.empty())
    contact_.init(m.surf_to_node, m.surf_faces, x_.data(), p_.a, p_.contact);
  compute_forces();
}

// ------------------------------------------------------------------ element batch kernels

void inverted_forces_for_elem(const Mat3& A, const Mat3& Ai, const Vec3& n, real_t g, real_t gm, real_t v0, real_t Ja,
                              const ElemScalars& s, real_t* out12) {
  const real_t gn = 1.0 + s.iso * (g - 1.0);
  const Mat3 Ginv = (1.0 / g) * Mat3::Identity() + (1.0 / gn - 1.0 / g) * n * n.transpose();
  const Mat3 Mm = Ai * Ginv;
  const real_t mu = s.mu_white + (s.mu_gray - s.mu_white) * gm;
  const NeoHookean law{s.K, s.eps};
  const Mat3 P = law.stress_inverted(A * Mm, mu, Ja);
  const Mat3 Fo = -(g * g * gn * v0) * P * Mm.transpose();  // columns: forces on nodes 1..3
  for (int r = 0; r < 3; ++r) {
    out12[r] = -(Fo(r, 0) + Fo(r, 1) + Fo(r, 2));
    for (int j = 0; j < 3; ++j) out12[3 * (j + 1) + r] = Fo(r, j);
  }
}

namespace kbase {
#include "kernels/elem_kernels.inl"
}  // namespace kbase

// The ISA variants use GCC's target/optimize pragmas. clang (used only for the TSan and fuzz
// builds, scripts/test.sh) has no such pragmas: there the three namespaces are the baseline code.
#if !defined(__clang__)
#pragma GCC push_options
#pragma GCC target("avx2")
// AVX2 without FMA (CI machines without AVX-512); no contraction either way.
#pragma GCC optimize("fp-contract=off")
#endif
namespace kavx2 {
#include "kernels/elem_kernels.inl"
}  // namespace kavx2
#if !defined(__clang__)
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("avx2,avx512f,avx512dq,avx512vl")
// AVX-512F has its own FMA instructions and GCC contracts a*b+c by default in C++: switch
// contraction off so this build gives the same bits as the baseline one.
#pragma GCC optimize("fp-contract=off")
#endif
namespace kavx512 {
#include "kernels/elem_kernels.inl"
}  // namespace kavx512
#if !defined(__clang__)
#pragma GCC pop_options
#endif

namespace {
bool cpu_has_avx512() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
}
bool cpu_has_avx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
}

// Dispatch to one instruction-set build; separate functions so each carries its target.
template <int M>
void volumes_batch_m(int isa, const ElemArrays& E, const real_t* x, index_t e0, index_t nb, const ElemScalars& s,
                     real_t* vn, real_t* vn0) {
  if (isa == 2)
    kavx512::volumes_for_elem_batch<M>(E, x, e0, nb, s, vn, vn0);
  else if (isa == 1)
    kavx2::volumes_for_elem_batch<M>(E, x, e0, nb, s, vn, vn0);
  else
    kbase::volumes_for_elem_batch<M>(E, x, e0, nb, s, vn, vn0);
}
template <int M>
void forces_batch_m(int isa, const ElemArrays& E, const real_t* x, const real_t* jn, index_t e0, index_t nb,
                    const ElemScalars& s, real_t* f, index_t* inv, index_t* deg) {
  if (isa == 2)
    kavx512::forces_for_elem_batch<M>(E, x, jn, e0, nb, s, f, inv, deg);
  else if (isa == 1)
    kavx2::forces_for_elem_batch<M>(E, x, jn, e0, nb, s, f, inv, deg);
  else
    kbase::forces_for_elem_batch<M>(E, x, jn, e0, nb, s, f, inv, deg);
}
void volumes_batch(int isa, int mode, const ElemArrays& E, const real_t* x, index_t e0, index_t nb,
                   const ElemScalars& s, real_t* vn, real_t* vn0) {
  if (mode == kScatterAtomic)
    volumes_batch_m<kScatterAtomic>(isa, E, x, e0, nb, s, vn, vn0);
  else
    volumes_batch_m<kScatterDirect>(isa, E, x, e0, nb, s, vn, vn0);
}
void forces_batch(int isa, int mode, const ElemArrays& E, const real_t* x, const real_t* jn, index_t e0, index_t nb,
                  const ElemScalars& s, real_t* f, index_t* inv, index_t* deg) {
  if (mode == kScatterAtomic)
    forces_batch_m<kScatterAtomic>(isa, E, x, jn, e0, nb, s, f, inv, deg);
  else
    forces_batch_m<kScatterDirect>(isa, E, x, jn, e0, nb, s, f, inv, deg);
}
/// Length of the batch starting at e: at most kBatch tets, never past `end`.
inline index_t batch_len(index_t e, index_t end) { return std::min<index_t>(kBatch, end - e); }
}  // namespace

// ------------------------------------------------------------------ the step

int GrowthSolver::threads_for_run() const {
  int n = p_.scatter == ScatterVariant::Serial ? 1 : omp_get_max_threads();
  if (p_.min_tets_per_thread > 0) n = std::max(1, std::min<int>(n, nt_ / p_.min_tets_per_thread));
  return n;
}

void GrowthSolver::run_step_region(bool update) {
  const int mode = p_.scatter == ScatterVariant::Atomic          ? kAtomic
                   : p_.scatter == ScatterVariant::ThreadBuffers ? kThreadBuf
                                                                 : kDirect;
  const int nthreads = threads_for_run();
  const size_t N = static_cast<size_t>(nn_);
  if (mode == kThreadBuf && tbuf_threads_ != nthreads) {
    tbuf_.assign(static_cast<size_t>(nthreads) * 5 * N, 0.0);
    tbuf_threads_ = nthreads;
  }
  thr_vmax_.assign(static_cast<size_t>(nthreads), 0.0);
  thr_jmin_.assign(static_cast<size_t>(nthreads), std::numeric_limits<real_t>::infinity());
  thr_bad_.assign(static_cast<size_t>(nthreads), 0);
  std::vector<int> thr_moved(static_cast<size_t>(nthreads), 0);
  std::fill(blk_inv_.begin(), blk_inv_.end(), 0);
  std::fill(blk_deg_.begin(), blk_deg_.end(), 0);

  const ElemScalars sc{p_.growth.alpha(t_),
                       1.0 / p_.growth.H(t_),
                       p_.growth.sharpness,
                       p_.growth_mode == GrowthMode::Isotropic ? 1.0 : 0.0,
                       p_.law.K,
                       p_.law.eps,
                       p_.mu_gray,
                       p_.mu_white};
  const ElemArrays EA{tets_.data(), a0inv_.data(), v0_.data(),
                      nrm_.data(),  ybar_.data(),  grbar_.data(),
                      g_.data(),    gm_.data(),    static_cast<size_t>(nt_)};
  const real_t* xp = x_.data();
  const int isa = isa_;
  const real_t dt = dt_, rho = p_.rho, gamma = p_.gamma;
  const bool do_contact = contact_.enabled();
  double tm[6] = {0, 0, 0, 0, 0, 0};
  const ElemSchedule& S = sched_;
  // This evaluation writes buffer w; its node update zeroes the other one for the next step.
  const int w = cur_ ^ 1;
  const bool zero_first = !next_zeroed_;
  real_t* vnw = vn_[w].data();
  real_t* vn0w = vn0_[w].data();
  real_t* fw = f_[w].data();
  real_t* vnz = vn_[cur_].data();
  real_t* vn0z = vn0_[cur_].data();
  real_t* fz = f_[cur_].data();

#pragma omp parallel num_threads(nthreads)
  {
    const int tid = omp_get_thread_num();
    const int nthr = omp_get_num_threads();
    double tl = 0;
#pragma omp master
    tl = omp_get_wtime();
    auto lap = [&](int phase) {
#pragma omp master
      {
        const double now = omp_get_wtime();
        tm[phase] += now - tl;
        tl = now;
      }
    };
    real_t* my_vn = vnw;
    real_t* my_vn0 = vn0w;
    real_t* my_f = fw;
    if (mode == kThreadBuf) {
      real_t* base = &tbuf_[static_cast<size_t>(tid) * 5 * N];
      std::fill(base, base + 5 * N, 0.0);
      my_vn = base;
      my_vn0 = base + N;
      my_f = base + 2 * N;
    }
    if (zero_first) {  // first evaluation after construction / compute_forces / set_state
#pragma omp for schedule(static)
      for (index_t i = 0; i < nn_; ++i) {
        const size_t I = static_cast<size_t>(i);
        vnw[I] = 0;
        vn0w[I] = 0;
        fw[3 * I] = fw[3 * I + 1] = fw[3 * I + 2] = 0;
      }
    }
    // ---- phase 1: element volumes, growth factors -> nodal volumes
    for (index_t c = 0; c < S.num_colours(); ++c) {
#pragma omp for schedule(static)
      for (index_t ib = S.colour_begin[static_cast<size_t>(c)]; ib < S.colour_begin[static_cast<size_t>(c) + 1]; ++ib) {
        const index_t b = S.colour_blocks[static_cast<size_t>(ib)];
        const index_t end = S.block_begin[static_cast<size_t>(b) + 1];
        for (index_t e = S.block_begin[static_cast<size_t>(b)]; e < end;) {
          const index_t nb = batch_len(e, end);
          volumes_batch(isa, mode, EA, xp, e, nb, sc, my_vn, my_vn0);
          e += nb;
        }
      }
    }
    if (mode == kThreadBuf) {
#pragma omp for schedule(static)
      for (index_t i = 0; i < nn_; ++i) {
        real_t a = 0, b = 0;
        for (int t = 0; t < nthr; ++t) {
          a += tbuf_[static_cast<size_t>(t) * 5 * N + static_cast<size_t>(i)];
          b += tbuf_[static_cast<size_t>(t) * 5 * N + N + static_cast<size_t>(i)];
        }
        vnw[static_cast<size_t>(i)] = a;
        vn0w[static_cast<size_t>(i)] = b;
      }
    }
    lap(0);
    // ---- nodal J (the element forces read it at all 4 nodes)
    {
      real_t jmin = std::numeric_limits<real_t>::infinity();
#pragma omp for schedule(static)
      for (index_t i = 0; i < nn_; ++i) {
        const size_t I = static_cast<size_t>(i);
        const real_t j = vnw[I] / vn0w[I];
        jn_[I] = j;
        jmin = std::min(jmin, j);
      }
      thr_jmin_[static_cast<size_t>(tid)] = jmin;
    }
    lap(1);
    // ---- phase 2: contact pair forces (reads x and the complete vn0 only; writes per-pair
    // slots, so no barrier is needed before the element forces)
    if (do_contact) contact_.compute_pair_forces_for_surf_verts(xp, vn0w, gr_.data(), rho, p_.law.K, dt, true);
    lap(3);
    // ---- phase 3: element stresses -> nodal forces (nodal J formed per tet from vn/vn0)
    for (index_t c = 0; c < S.num_colours(); ++c) {
#pragma omp for schedule(static)
      for (index_t ib = S.colour_begin[static_cast<size_t>(c)]; ib < S.colour_begin[static_cast<size_t>(c) + 1]; ++ib) {
        const index_t b = S.colour_blocks[static_cast<size_t>(ib)];
        const index_t end = S.block_begin[static_cast<size_t>(b) + 1];
        index_t* inv = &blk_inv_[static_cast<size_t>(b)];
        index_t* deg = &blk_deg_[static_cast<size_t>(b)];
        for (index_t e = S.block_begin[static_cast<size_t>(b)]; e < end;) {
          const index_t nb = batch_len(e, end);
          forces_batch(isa, mode, EA, xp, jn_.data(), e, nb, sc, my_f, inv, deg);
          e += nb;
        }
      }
    }
    if (mode == kThreadBuf) {
#pragma omp for schedule(static)
      for (index_t i = 0; i < nn_; ++i)
        for (int d = 0; d < 3; ++d) {
          real_t a = 0;
          for (int t = 0; t < nthr; ++t)
            a += tbuf_[static_cast<size_t>(t) * 5 * N + 2 * N + 3 * static_cast<size_t>(i) + d];
          fw[3 * static_cast<size_t>(i) + d] = a;
        }
    }
    lap(2);
    // ---- phase 4: contact sums into f (every element force is in: barrier above)
    if (do_contact) contact_.add_forces_for_surf_verts(xp, p_.law.K, fw);
    lap(3);
    // ---- phase 5: nodal J; semi-implicit Euler; zero the other buffer for the next step
    {
      real_t vmax2 = 0;
      index_t bad = 0;
      if (update) {
#pragma omp for schedule(static) nowait
        for (index_t i = 0; i < nn_; ++i) {
          const size_t I = static_cast<size_t>(i);
          const real_t vol0 = vn0w[I];
          const real_t inv_m = dt / (rho * vol0);
          real_t sp2 = 0;
          bool ok = true;
          for (int d = 0; d < 3; ++d) {
            real_t& vv = v_[3 * I + static_cast<size_t>(d)];
            vv += (fw[3 * I + static_cast<size_t>(d)] - gamma * vol0 * vv) * inv_m;
            real_t& xx = x_[3 * I + static_cast<size_t>(d)];
            xx += vv * dt;
            sp2 += vv * vv;
            ok = ok && std::isfinite(vv) && std::isfinite(xx);
          }
          if (!ok) ++bad;
          vmax2 = std::max(vmax2, sp2);
          vnz[I] = 0;
          vn0z[I] = 0;
          fz[3 * I] = fz[3 * I + 1] = fz[3 * I + 2] = 0;
        }
      }
      thr_vmax_[static_cast<size_t>(tid)] = vmax2;
      thr_bad_[static_cast<size_t>(tid)] = bad;
    }
    // the surface-vertex loop reads x of other threads' nodes: wait for the update
    if (update && do_contact) {
#pragma omp barrier
      contact_.mark_moved_for_surf_verts(x_.data(), &thr_moved[static_cast<size_t>(tid)]);
    }
    lap(4);
  }
  cur_ = w;
  next_zeroed_ = update;
  times_.volumes += tm[0];
  times_.nodal_j += tm[1];
  times_.forces += tm[2];
  times_.contact += tm[3];
  times_.update += tm[4];

  StepStats st;
  for (index_t b = 0; b < sched_.num_blocks(); ++b) {
    st.inverted += blk_inv_[static_cast<size_t>(b)];
    st.degenerate += blk_deg_[static_cast<size_t>(b)];
  }
  st.min_nodal_J = std::numeric_limits<real_t>::infinity();
  int moved = 0;
  for (int t = 0; t < nthreads; ++t) {
    st.min_nodal_J = std::min(st.min_nodal_J, thr_jmin_[static_cast<size_t>(t)]);
    st.max_speed = std::max(st.max_speed, thr_vmax_[static_cast<size_t>(t)]);
    st.nonfinite += thr_bad_[static_cast<size_t>(t)];
    moved |= thr_moved[static_cast<size_t>(t)];
  }
  st.max_speed = std::sqrt(st.max_speed);
  if (update && moved) {
    const double t0 = omp_get_wtime();
    contact_.rebuild_for_surf_verts(x_.data());
    times_.rebuild += omp_get_wtime() - t0;
    st.contact_rebuilt = true;
  }
  stats_ = st;
}

void GrowthSolver::compute_forces() { run_step_region(false); }

int GrowthSolver::step(int n) {
  for (int i = 0; i < n; ++i) {
    run_step_region(true);
    t_ += dt_;
    ++steps_;
    if (stats_.nonfinite > 0 || !(stats_.min_nodal_J > 0)) return i + 1;
  }
  return n;
}

void GrowthSolver::set_state(const std::vector<real_t>& x, const std::vector<real_t>& v, real_t t, std::int64_t steps) {
  if (x.size() != x_.size() || v.size() != v_.size())
    throw std::invalid_argument("set_state: x and v must be #N x 3 with N = " + std::to_string(nn_));
  x_ = x;
  v_ = v;
  t_ = t;
  steps_ = steps;
  if (contact_.enabled()) contact_.rebuild_for_surf_verts(x_.data());
  compute_forces();
}

std::vector<real_t> GrowthSolver::growth_factor_per_tet() const {
  std::vector<real_t> out(static_cast<size_t>(nt_));
  for (size_t k = 0; k < out.size(); ++k) out[static_cast<size_t>(sched_.perm[k])] = g_[k];
  return out;
}

std::vector<real_t> GrowthSolver::cortex_indicator_per_tet() const {
  std::vector<real_t> out(static_cast<size_t>(nt_));
  for (size_t k = 0; k < out.size(); ++k) out[static_cast<size_t>(sched_.perm[k])] = gm_[k];
  return out;
}

// ------------------------------------------------------------------ diagnostics

real_t GrowthSolver::elastic_energy() {
  compute_forces();  // g, gm, vn0, jn at the current x and t
  const NeoHookean dev{0.0, p_.law.eps};
  const size_t T = static_cast<size_t>(nt_);
  const bool iso = p_.growth_mode == GrowthMode::Isotropic;
  std::vector<real_t> blk(static_cast<size_t>(sched_.num_blocks()), 0.0);
#pragma omp parallel for schedule(static) num_threads(threads_for_run())
  for (index_t b = 0; b < sched_.num_blocks(); ++b) {
    real_t sum = 0;
    for (index_t k = sched_.block_begin[static_cast<size_t>(b)]; k < sched_.block_begin[static_cast<size_t>(b) + 1];
         ++k) {
      const size_t e = static_cast<size_t>(k);
      Vec3 X[4];
      for (int a = 0; a < 4; ++a) {
        const size_t n = static_cast<size_t>(tets_[4 * e + static_cast<size_t>(a)]);
        X[a] = Vec3(x_[3 * n], x_[3 * n + 1], x_[3 * n + 2]);
      }
      Mat3 A, Ai;
      for (int j = 0; j < 3; ++j) A.col(j) = X[j + 1] - X[0];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) Ai(r, c) = a0inv_[static_cast<size_t>(3 * r + c) * T + e];
      const Vec3 n(nrm_[e], nrm_[T + e], nrm_[2 * T + e]);
      const real_t g = g_[e], gn = iso ? g : 1.0;
      const Mat3 Ginv = (1.0 / g) * Mat3::Identity() + (1.0 / gn - 1.0 / g) * n * n.transpose();
      const real_t mu = p_.mu_white + (p_.mu_gray - p_.mu_white) * gm_[e];
      sum += g * g * gn * v0_[e] * dev.energy(A * Ai * Ginv, mu);
    }
    blk[static_cast<size_t>(b)] = sum;
  }
  real_t E = 0;
  for (real_t s : blk) E += s;
  for (index_t i = 0; i < nn_; ++i) {
    const real_t d = jn_[static_cast<size_t>(i)] - 1.0;
    E += 0.5 * p_.law.K * vn0_[cur_][static_cast<size_t>(i)] * d * d;
  }
  return E;
}

real_t GrowthSolver::kinetic_energy() const {
  real_t E = 0;
  for (index_t i = 0; i < nn_; ++i) {
    const size_t I = static_cast<size_t>(i);
    E += 0.5 * p_.rho * vn0_[cur_][I] *
         (v_[3 * I] * v_[3 * I] + v_[3 * I + 1] * v_[3 * I + 1] + v_[3 * I + 2] * v_[3 * I + 2]);
  }
  return E;
}

StableStepReport GrowthSolver::stable_step() const {
  StableStepReport r;
  r.min_altitude = std::numeric_limits<real_t>::infinity();
  const size_t T = static_cast<size_t>(nt_);
  for (size_t k = 0; k < T; ++k) {
    Vec3 X[4];
    for (int a = 0; a < 4; ++a) {
      const size_t n = static_cast<size_t>(tets_[4 * k + static_cast<size_t>(a)]);
      X[a] = Vec3(x_[3 * n], x_[3 * n + 1], x_[3 * n + 2]);
    }
    // altitude over face opposite node a = 3 V / area(face a); smallest = 3 V / largest area
    real_t amax = 0;
    for (int a = 0; a < 4; ++a) {
      const Vec3& p = X[(a + 1) % 4];
      const Vec3& q = X[(a + 2) % 4];
      const Vec3& s = X[(a + 3) % 4];
      amax = std::max(amax, 0.5 * (q - p).cross(s - p).norm());
    }
    const real_t V = std::abs((X[1] - X[0]).dot((X[2] - X[0]).cross(X[3] - X[0]))) / 6.0;
    const real_t h = amax > 0 ? 3 * V / amax : 0;
    if (h < r.min_altitude) {
      r.min_altitude = h;
      r.tet = sched_.perm[k];
    }
  }
  const real_t mu_max = std::max(p_.mu_gray, p_.mu_white);
  r.dt_cfl = r.min_altitude / std::sqrt((p_.law.K + 4.0 / 3.0 * mu_max) / p_.rho);
  return r;
}

size64_t estimate_solver_bytes(index_t nodes, index_t tets, index_t surface_vertices) {
  const double T = tets, N = nodes, S = surface_vertices;
  const double elem = (16 + 72 + 8 + 24 + 16 + 16 + 4) * T;           // ids, A0^-1, V0, n, ybar/grbar, g/gm, perm
  const double sched = 4 * (T / 2048 + 1) + 8 * (T / 2048 + 1) + 64;  // block starts, counters, colours
  const double node = 144 * N;
  const double contact = S > 0 ? 89 * S + 64 * kEstimatedPairsPerSurfVert * S : 0;
  return static_cast<size64_t>(elem + sched + node + contact);
}

size64_t GrowthSolver::state_bytes() const {
  auto v = [](const auto& c) { return static_cast<size64_t>(c.size() * sizeof(c[0])); };
  return v(tets_) + v(a0inv_) + v(v0_) + v(nrm_) + v(ybar_) + v(grbar_) + v(g_) + v(gm_) + v(x_) + v(v_) + v(f_[0]) +
         v(f_[1]) + v(vn_[0]) + v(vn_[1]) + v(vn0_[0]) + v(vn0_[1]) + v(jn_) + v(gr_) + v(blk_inv_) + v(blk_deg_) +
         v(tbuf_) + v(sched_.perm) + v(sched_.block_begin) + v(sched_.colour_begin) + v(sched_.colour_blocks) +
         contact_.bytes();
}

}  // namespace cf
