#include "kernels/solver.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "kernels/elem_kernels.hpp"
#include "kernels/fast_math.hpp"
#include "kernels/laws.hpp"

namespace cf {

namespace {
bool cpu_has_avx512();
bool cpu_has_avx2();
}  // namespace

const char* kernel_isa_name(KernelIsa isa) {
  switch (isa) {
    case KernelIsa::Avx512:
      return "avx512";
    case KernelIsa::Avx2:
      return "avx2";
    case KernelIsa::Baseline:
      break;
  }
  return "baseline";
}

real_t SolverParams::time_step() const { return dt > 0 ? dt : dt_factor * a * std::sqrt(rho / law.K); }

GrowthSolver::GrowthSolver(const SolverMesh& m, const SolverParams& params) : p_(params) {
  nn_ = static_cast<index_t>(m.x0.size() / 3);
  nt_ = static_cast<index_t>(m.tets.size() / 4);
  const size_t N = static_cast<size_t>(nn_), T = static_cast<size_t>(nt_);
  if (m.x0.size() != 3 * N || m.tets.size() != 4 * T || nn_ == 0 || nt_ == 0)
    throw std::invalid_argument("solver mesh: x0 must be #N x 3 and tets #T x 4, both non-empty");
  if (m.depth.size() != N || m.gr.size() != N || m.node_normal.size() != 3 * N)
    throw std::invalid_argument("solver mesh: depth, gr (#N) and node_normal (#N x 3) must match the node count");
  if ((!m.alpha_scale.empty() && m.alpha_scale.size() != N) || (!m.H_scale.empty() && m.H_scale.size() != N))
    throw std::invalid_argument("solver mesh: alpha_scale and H_scale must be empty or #N");
  for (size_t i = 0; i < m.H_scale.size(); ++i)
    if (!(m.H_scale[i] > 0 && std::isfinite(m.H_scale[i])))
      throw std::invalid_argument("solver mesh: H_scale of node " + std::to_string(i) + " is not a finite value > 0");
  for (size_t i = 0; i < m.alpha_scale.size(); ++i)
    if (!(m.alpha_scale[i] >= 0 && std::isfinite(m.alpha_scale[i])))
      throw std::invalid_argument("solver mesh: alpha_scale of node " + std::to_string(i) +
                                  " is not a finite value >= 0");
  for (index_t i : m.tets)
    if (i < 0 || i >= nn_)
      throw std::invalid_argument("solver mesh: tet node index out of range: " + std::to_string(i));
  if (!(p_.rho > 0) || !(p_.law.K > 0) || !(p_.a > 0) || !(p_.law.eps > 0) || p_.gamma < 0)
    throw std::invalid_argument("solver parameters: rho, K, a, eps must be > 0 and gamma >= 0");
  if (p_.law.kind == MaterialLaw::MooneyRivlin && !(p_.law.mr_beta >= 0 && p_.law.mr_beta <= 1))
    throw std::invalid_argument("solver parameters: the Mooney-Rivlin fraction mr_beta must be in [0, 1]");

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
  if (!m.alpha_scale.empty()) alpha_scale_.resize(T);
  for (size_t k = 0; k < T; ++k) {
    const size_t e = static_cast<size_t>(sched_.perm[k]);
    Vec3 X[4], nsum = Vec3::Zero(), nfirst = Vec3::Zero();
    real_t ysum = 0, gsum = 0, asum = 0, hsum = 0;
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
      if (!m.alpha_scale.empty()) asum += m.alpha_scale[static_cast<size_t>(n)];
      if (!m.H_scale.empty()) hsum += m.H_scale[static_cast<size_t>(n)];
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
    // Regional maps (growth_law.hpp): the tet's multipliers are the means over its 4 nodes; the
    // H multiplier is folded into the depth (ybar / (H s_H) = (ybar / s_H) / H). A mean of 1
    // is exactly 1 and ybar / 1 = ybar: a uniform map of 1 keeps the bits of a run without one.
    if (!m.H_scale.empty()) ybar_[k] = ybar_[k] / (hsum / 4);
    if (!m.alpha_scale.empty()) alpha_scale_[k] = asum / 4;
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
  isa_ = p_.allow_avx512 && cpu_has_avx512() ? KernelIsa::Avx512
         : p_.allow_avx2 && cpu_has_avx2()   ? KernelIsa::Avx2
                                             : KernelIsa::Baseline;
  if (p_.contact.enabled && !m.surf_to_node.empty())
    contact_.init(m.surf_to_node, m.surf_faces, x_.data(), p_.a, p_.contact);
  compute_forces();
}

// ------------------------------------------------------------------ element batch kernels

// Each build names its x^-1/3 (elem_kernels.inl calls kernel_inv_cbrt): the same bits in all.
#if !defined(__x86_64__) && !defined(__clang__)
// Other architectures (aarch64: NEON, 2 doubles per vector) build the baseline code only, and
// it vectorises there once the selects can be if-converted: no-trapping-math, as for AVX2
// below (the same values, no masked arithmetic in NEON either).
#pragma GCC push_options
#pragma GCC optimize("no-trapping-math")
#endif
namespace kbase {
CF_SIMD_INLINE real_t kernel_inv_cbrt(real_t x) { return inv_cbrt_vec(x); }
inline constexpr bool kVolumesGatherInSimdLoop = false;
#include "kernels/elem_kernels.inl"
}  // namespace kbase
#if !defined(__x86_64__) && !defined(__clang__)
#pragma GCC pop_options
#endif

#if defined(__x86_64__)
// The ISA variants use GCC's target/optimize pragmas. clang (used only for the TSan and fuzz
// builds, scripts/test.sh) has no such pragmas: there the three namespaces are the baseline code.
#if !defined(__clang__)
#pragma GCC push_options
#pragma GCC target("avx2")
// AVX2 without FMA (CI machines without AVX-512); no contraction either way.
// no-trapping-math: without it GCC does not if-convert the loops' selects (the operations
// that the select guards "could trap", and AVX2 has no masked arithmetic to hide them), and
// leaves both element loops scalar ("control flow in loop"). It changes no value: IEEE
// results are the same, only the floating-point exception flags, which nothing reads, may be
// raised by operations of lanes a select then discards.
#pragma GCC optimize("fp-contract=off", "no-trapping-math")
#endif
namespace kavx2 {
// AVX2 has no int64 <-> double conversions: the same guess without them
CF_SIMD_INLINE real_t kernel_inv_cbrt(real_t x) { return inv_cbrt_vec_avx2(x); }
inline constexpr bool kVolumesGatherInSimdLoop = true;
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
CF_SIMD_INLINE real_t kernel_inv_cbrt(real_t x) { return inv_cbrt_vec(x); }
inline constexpr bool kVolumesGatherInSimdLoop = false;
#include "kernels/elem_kernels.inl"
}  // namespace kavx512
#if !defined(__clang__)
#pragma GCC pop_options
#endif
#else
// not x86-64: no AVX builds; the run-time selection never picks them (cpu_has_* are false)
namespace kavx2 = kbase;
namespace kavx512 = kbase;
#endif

namespace {
#if defined(__x86_64__)
bool cpu_has_avx512() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
}
bool cpu_has_avx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
}
#else
bool cpu_has_avx512() { return false; }
bool cpu_has_avx2() { return false; }
#endif

}  // namespace

// A named namespace, not an anonymous one: GrowthSolver::StepContext holds an ElemKernels, and
// GCC rejects a class member of internal-linkage type when this file is part of a unity build
// (-Wsubobject-linkage; the ASan and fuzz presets build unity).
namespace solver_detail {

/// One batch of the volume / force kernel (elem_kernels.inl), one signature for every ISA,
/// scatter mode and law.
using VolumesBatchFn = void (*)(const ElemArrays&, const real_t* x, index_t e0, index_t nb, const ElemPhysics&,
                                real_t* vn, real_t* vn0);
using ForcesBatchFn = void (*)(const ElemArrays&, const real_t* x, const real_t* jn, index_t e0, index_t nb,
                               const ElemPhysics&, real_t* f, index_t* inv, index_t* deg);
struct ElemKernels {
  VolumesBatchFn volumes;
  ForcesBatchFn forces;
};

template <class Law, ScatterMode M, bool ScaledAlpha>
ElemKernels elem_kernels_for(KernelIsa isa) {
  switch (isa) {
    case KernelIsa::Avx512:
      return {kavx512::volumes_for_elem_batch_entry<M, ScaledAlpha>, kavx512::forces_for_elem_batch_entry<Law, M>};
    case KernelIsa::Avx2:
      return {kavx2::volumes_for_elem_batch_entry<M, ScaledAlpha>, kavx2::forces_for_elem_batch_entry<Law, M>};
    case KernelIsa::Baseline:
      break;
  }
  return {kbase::volumes_for_elem_batch_entry<M, ScaledAlpha>, kbase::forces_for_elem_batch_entry<Law, M>};
}

template <class Law, bool ScaledAlpha>
ElemKernels elem_kernels_for_mode(KernelIsa isa, ScatterMode mode) {
  return mode == ScatterMode::Atomic ? elem_kernels_for<Law, ScatterMode::Atomic, ScaledAlpha>(isa)
                                     : elem_kernels_for<Law, ScatterMode::Direct, ScaledAlpha>(isa);
}

/// The kernels of one evaluation. Thread buffers are plain adds into the thread's own arrays.
/// scaled_alpha: a regional alpha map is present (the volume kernel reads ElemArrays::alpha_scale);
/// without one the kernels are those of a build without maps.
ElemKernels select_elem_kernels(KernelIsa isa, ScatterMode mode, const MaterialParams& m, bool scaled_alpha) {
  return with_material_law(m, [&](auto law) {
    using Law = decltype(law);
    return scaled_alpha ? elem_kernels_for_mode<Law, true>(isa, mode) : elem_kernels_for_mode<Law, false>(isa, mode);
  });
}

/// Length of the batch starting at e: at most kElemBatch tets, never past `end`.
inline index_t batch_len(index_t e, index_t end) { return std::min<index_t>(kElemBatch, end - e); }

/// Wall time per phase, kept by the master thread: lap(p) adds the time since the last lap to
/// slot p. Called by every thread (the other threads do nothing).
class PhaseClock {
 public:
  explicit PhaseClock(PhaseTimes* acc) : acc_(acc) {
#pragma omp master
    last_ = omp_get_wtime();
  }
  void lap(StepPhase p) {
#pragma omp master
    {
      const double now = omp_get_wtime();
      (*acc_)[p] += now - last_;
      last_ = now;
    }
  }

 private:
  PhaseTimes* acc_;
  double last_ = 0;
};
}  // namespace solver_detail
using namespace solver_detail;

// ------------------------------------------------------------------ the step

/// What every phase of one evaluation reads. The evaluation writes buffer w = cur ^ 1 (vn, vn0,
/// f below); its node update zeroes buffer cur (the *_next arrays) for the next step.
struct GrowthSolver::StepContext {
  bool update;          // move the nodes (step) or only evaluate (compute_forces)
  bool zero_first;      // buffer w is not yet zero (first evaluation after construction / set_state)
  bool contact;         // contact forces on
  int nthreads;         // threads of the region
  ScatterMode mode;     // how the element kernels add into nodes
  ElemKernels kernels;  // batch kernels for this ISA, mode and law
  ElemArrays elems;
  ElemPhysics physics;
  int w;  // buffer written by this evaluation
  real_t *vn, *vn0, *f;
  real_t *vn_next, *vn0_next, *f_next;
  std::vector<int> thr_moved;  // per thread: a surface vertex moved past the rebuild threshold
  PhaseTimes times;            // this evaluation's phase times (master thread)
};

/// The nodal arrays one thread's element kernels add into: the shared buffer w, or the
/// thread's own slice of tbuf_ (ThreadBuffers).
struct GrowthSolver::ScatterTargets {
  real_t *vn, *vn0, *f;
};

int GrowthSolver::threads_for_run() const {
  int n = p_.scatter == ScatterVariant::Serial ? 1 : omp_get_max_threads();
  if (p_.min_tets_per_thread > 0) n = std::max(1, std::min<int>(n, nt_ / p_.min_tets_per_thread));
  return n;
}

GrowthSolver::StepContext GrowthSolver::make_step_context(bool update) {
  StepContext c;
  c.update = update;
  c.zero_first = !next_zeroed_;
  c.contact = contact_.enabled();
  c.nthreads = threads_for_run();
  c.mode = scatter_mode(p_.scatter);
  c.kernels = select_elem_kernels(isa_, c.mode, p_.law, !alpha_scale_.empty());
  c.elems = {tets_.data(), a0inv_.data(),           v0_.data(), nrm_.data(), ybar_.data(), grbar_.data(), g_.data(),
             gm_.data(),   static_cast<size_t>(nt_)};
  if (!alpha_scale_.empty()) c.elems.alpha_scale = alpha_scale_.data();
  c.physics = {p_.law, ShearModulus{p_.mu_gray, p_.mu_white}, GrowthKinematics::at(p_.growth, p_.growth_mode, t_)};
  c.w = cur_ ^ 1;
  c.vn = vn_[c.w].data();
  c.vn0 = vn0_[c.w].data();
  c.f = f_[c.w].data();
  c.vn_next = vn_[cur_].data();
  c.vn0_next = vn0_[cur_].data();
  c.f_next = f_[cur_].data();
  c.thr_moved.assign(static_cast<size_t>(c.nthreads), 0);

  const size_t N = static_cast<size_t>(nn_), nthr = static_cast<size_t>(c.nthreads);
  if (c.mode == ScatterMode::ThreadBuffers && tbuf_threads_ != c.nthreads) {
    tbuf_.assign(nthr * 5 * N, 0.0);
    tbuf_threads_ = c.nthreads;
  }
  thr_vmax_.assign(nthr, 0.0);
  thr_jmin_.assign(nthr, std::numeric_limits<real_t>::infinity());
  thr_bad_.assign(nthr, 0);
  std::fill(blk_inv_.begin(), blk_inv_.end(), 0);
  std::fill(blk_deg_.begin(), blk_deg_.end(), 0);
  return c;
}

void GrowthSolver::run_step_region(bool update) {
  StepContext c = make_step_context(update);
#pragma omp parallel num_threads(c.nthreads)
  {
    PhaseClock clock(&c.times);
    const ScatterTargets out = scatter_targets_for_thread(c);
    if (c.zero_first) zero_buffers_for_nodes(c);
    volumes_for_elems(c, out);
    if (c.mode == ScatterMode::ThreadBuffers) reduce_thread_volumes_for_nodes(c);
    clock.lap(StepPhase::Volumes);
    nodal_j_for_nodes(c);
    clock.lap(StepPhase::NodalJ);
    if (c.contact) contact_pair_forces_for_surf_verts(c);
    clock.lap(StepPhase::Contact);
    forces_for_elems(c, out);
    if (c.mode == ScatterMode::ThreadBuffers) reduce_thread_forces_for_nodes(c);
    clock.lap(StepPhase::Forces);
    if (c.contact) contact_forces_for_surf_verts(c);
    clock.lap(StepPhase::Contact);
    update_for_nodes(c);
    if (c.update && c.contact) moved_check_for_surf_verts(c);
    clock.lap(StepPhase::Update);
  }
  finish_step(c);
}

GrowthSolver::ScatterTargets GrowthSolver::scatter_targets_for_thread(const StepContext& c) {
  if (c.mode != ScatterMode::ThreadBuffers) return {c.vn, c.vn0, c.f};
  const size_t N = static_cast<size_t>(nn_);
  real_t* base = &tbuf_[static_cast<size_t>(omp_get_thread_num()) * 5 * N];
  std::fill(base, base + 5 * N, 0.0);
  return {base, base + N, base + 2 * N};
}

void GrowthSolver::zero_buffers_for_nodes(const StepContext& c) {
#pragma omp for schedule(static)
  for (index_t i = 0; i < nn_; ++i) {
    const size_t I = static_cast<size_t>(i);
    c.vn[I] = 0;
    c.vn0[I] = 0;
    c.f[3 * I] = c.f[3 * I + 1] = c.f[3 * I + 2] = 0;
  }
}

/// Element volumes and growth factors -> nodal volumes, colour by colour.
void GrowthSolver::volumes_for_elems(const StepContext& c, const ScatterTargets& out) {
  const ElemSchedule& S = sched_;
  const real_t* x = x_.data();
  for (index_t col = 0; col < S.num_colours(); ++col) {
#pragma omp for schedule(static)
    for (index_t ib = S.colour_begin[static_cast<size_t>(col)]; ib < S.colour_begin[static_cast<size_t>(col) + 1];
         ++ib) {
      const index_t b = S.colour_blocks[static_cast<size_t>(ib)];
      const index_t end = S.block_begin[static_cast<size_t>(b) + 1];
      for (index_t e = S.block_begin[static_cast<size_t>(b)]; e < end;) {
        const index_t nb = batch_len(e, end);
        c.kernels.volumes(c.elems, x, e, nb, c.physics, out.vn, out.vn0);
        e += nb;
      }
    }
  }
}

/// Thread buffers: vn, vn0 = sums of the threads' buffers, in thread order.
void GrowthSolver::reduce_thread_volumes_for_nodes(const StepContext& c) {
  const size_t N = static_cast<size_t>(nn_);
#pragma omp for schedule(static)
  for (index_t i = 0; i < nn_; ++i) {
    real_t a = 0, b = 0;
    for (int t = 0; t < c.nthreads; ++t) {
      a += tbuf_[static_cast<size_t>(t) * 5 * N + static_cast<size_t>(i)];
      b += tbuf_[static_cast<size_t>(t) * 5 * N + N + static_cast<size_t>(i)];
    }
    c.vn[static_cast<size_t>(i)] = a;
    c.vn0[static_cast<size_t>(i)] = b;
  }
}

/// J_i = Vn/Vn0 (the element forces read it at all 4 nodes); per-thread minimum.
void GrowthSolver::nodal_j_for_nodes(const StepContext& c) {
  real_t jmin = std::numeric_limits<real_t>::infinity();
#pragma omp for schedule(static)
  for (index_t i = 0; i < nn_; ++i) {
    const size_t I = static_cast<size_t>(i);
    const real_t j = c.vn[I] / c.vn0[I];
    jn_[I] = j;
    jmin = std::min(jmin, j);
  }
  thr_jmin_[static_cast<size_t>(omp_get_thread_num())] = jmin;
}

/// Contact pair forces: they read x and the complete vn0 only and write per-pair slots, so
/// the element forces need not wait for them (nowait).
void GrowthSolver::contact_pair_forces_for_surf_verts(const StepContext& c) {
  contact_.compute_pair_forces_for_surf_verts(x_.data(), c.vn0, gr_.data(), p_.rho, p_.law.K, dt_, true);
}

/// Element stresses -> nodal forces, colour by colour; per-block branch counters.
void GrowthSolver::forces_for_elems(const StepContext& c, const ScatterTargets& out) {
  const ElemSchedule& S = sched_;
  const real_t* x = x_.data();
  for (index_t col = 0; col < S.num_colours(); ++col) {
#pragma omp for schedule(static)
    for (index_t ib = S.colour_begin[static_cast<size_t>(col)]; ib < S.colour_begin[static_cast<size_t>(col) + 1];
         ++ib) {
      const index_t b = S.colour_blocks[static_cast<size_t>(ib)];
      const index_t end = S.block_begin[static_cast<size_t>(b) + 1];
      index_t* inv = &blk_inv_[static_cast<size_t>(b)];
      index_t* deg = &blk_deg_[static_cast<size_t>(b)];
      for (index_t e = S.block_begin[static_cast<size_t>(b)]; e < end;) {
        const index_t nb = batch_len(e, end);
        c.kernels.forces(c.elems, x, jn_.data(), e, nb, c.physics, out.f, inv, deg);
        e += nb;
      }
    }
  }
}

/// Thread buffers: f = sum of the threads' force buffers, in thread order.
void GrowthSolver::reduce_thread_forces_for_nodes(const StepContext& c) {
  const size_t N = static_cast<size_t>(nn_);
#pragma omp for schedule(static)
  for (index_t i = 0; i < nn_; ++i)
    for (int d = 0; d < 3; ++d) {
      real_t a = 0;
      for (int t = 0; t < c.nthreads; ++t)
        a += tbuf_[static_cast<size_t>(t) * 5 * N + 2 * N + 3 * static_cast<size_t>(i) + d];
      c.f[3 * static_cast<size_t>(i) + d] = a;
    }
}

/// Contact sums into f (every element force is in: the element loop ended with a barrier).
void GrowthSolver::contact_forces_for_surf_verts(const StepContext& c) {
  contact_.add_forces_for_surf_verts(x_.data(), p_.law.K, c.f);
}

/// Semi-implicit Euler v += (f - gamma Vn0 v) dt / (rho Vn0), x += v dt; NaN/Inf count and
/// max speed per thread; zero the other buffer for the next step (nowait). Without update
/// only the per-thread partials are reset.
void GrowthSolver::update_for_nodes(const StepContext& c) {
  real_t vmax2 = 0;
  index_t bad = 0;
  if (c.update) {
    const real_t dt = dt_, rho = p_.rho, gamma = p_.gamma;
#pragma omp for schedule(static) nowait
    for (index_t i = 0; i < nn_; ++i) {
      const size_t I = static_cast<size_t>(i);
      const real_t vol0 = c.vn0[I];
      const real_t inv_m = dt / (rho * vol0);
      real_t sp2 = 0;
      bool ok = true;
      for (int d = 0; d < 3; ++d) {
        real_t& vv = v_[3 * I + static_cast<size_t>(d)];
        vv += (c.f[3 * I + static_cast<size_t>(d)] - gamma * vol0 * vv) * inv_m;
        real_t& xx = x_[3 * I + static_cast<size_t>(d)];
        xx += vv * dt;
        sp2 += vv * vv;
        ok = ok && std::isfinite(vv) && std::isfinite(xx);
      }
      if (!ok) ++bad;
      vmax2 = std::max(vmax2, sp2);
      c.vn_next[I] = 0;
      c.vn0_next[I] = 0;
      c.f_next[3 * I] = c.f_next[3 * I + 1] = c.f_next[3 * I + 2] = 0;
    }
  }
  const size_t tid = static_cast<size_t>(omp_get_thread_num());
  thr_vmax_[tid] = vmax2;
  thr_bad_[tid] = bad;
}

/// Sets this thread's moved flag when one of its surface vertices passed the rebuild
/// threshold; the loop reads x of other threads' nodes, so it waits for the update first.
void GrowthSolver::moved_check_for_surf_verts(StepContext& c) {
#pragma omp barrier
  contact_.mark_moved_for_surf_verts(x_.data(), &c.thr_moved[static_cast<size_t>(omp_get_thread_num())]);
}

/// After the region: swap buffers, add the phase times, reduce the counters into stats_,
/// rebuild the contact lists when a surface vertex moved past the threshold.
void GrowthSolver::finish_step(StepContext& c) {
  cur_ = c.w;
  next_zeroed_ = c.update;
  for (int ph = 0; ph < kNumStepPhases; ++ph)
    times_.seconds[static_cast<size_t>(ph)] += c.times.seconds[static_cast<size_t>(ph)];

  StepStats st;
  for (index_t b = 0; b < sched_.num_blocks(); ++b) {
    st.inverted += blk_inv_[static_cast<size_t>(b)];
    st.degenerate += blk_deg_[static_cast<size_t>(b)];
  }
  st.min_nodal_J = std::numeric_limits<real_t>::infinity();
  int moved = 0;
  for (int t = 0; t < c.nthreads; ++t) {
    st.min_nodal_J = std::min(st.min_nodal_J, thr_jmin_[static_cast<size_t>(t)]);
    st.max_speed = std::max(st.max_speed, thr_vmax_[static_cast<size_t>(t)]);
    st.nonfinite += thr_bad_[static_cast<size_t>(t)];
    moved |= c.thr_moved[static_cast<size_t>(t)];
  }
  st.max_speed = std::sqrt(st.max_speed);
  if (c.update && moved) {
    const double t0 = omp_get_wtime();
    contact_.rebuild_for_surf_verts(x_.data());
    times_[StepPhase::Rebuild] += omp_get_wtime() - t0;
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
  MaterialParams deviatoric = p_.law;
  deviatoric.K = 0;  // the volumetric part is summed at the nodes below
  const ShearModulus mu{p_.mu_gray, p_.mu_white};
  const GrowthKinematics growth = GrowthKinematics::at(p_.growth, p_.growth_mode, t_);
  const size_t T = static_cast<size_t>(nt_);
  std::vector<real_t> blk(static_cast<size_t>(sched_.num_blocks()), 0.0);
  with_material_law(deviatoric, [&](const auto dev) {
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
        const real_t g = g_[e];
        const Mat3 Ginv = growth.inverse(n, g);
        sum +=
            GrowthKinematics::volume_ratio(g, growth.normal_factor(g)) * v0_[e] * dev.energy(A * Ai * Ginv, mu(gm_[e]));
      }
      blk[static_cast<size_t>(b)] = sum;
    }
  });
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
  return v(tets_) + v(a0inv_) + v(v0_) + v(nrm_) + v(ybar_) + v(grbar_) + v(g_) + v(gm_) + v(alpha_scale_) + v(x_) +
         v(v_) + v(f_[0]) + v(f_[1]) + v(vn_[0]) + v(vn_[1]) + v(vn0_[0]) + v(vn0_[1]) + v(jn_) + v(gr_) + v(blk_inv_) +
         v(blk_deg_) + v(tbuf_) + v(sched_.perm) + v(sched_.block_begin) + v(sched_.colour_begin) +
         v(sched_.colour_blocks) + contact_.bytes();
}

}  // namespace cf
