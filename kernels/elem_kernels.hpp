#pragma once
// Per-batch element kernels of the growth solver (LULESH level 2: loops over a set of tets).
// A batch is up to kElemBatch consecutive tets [e0, e0+nb) in schedule order. Each kernel
//   1. gathers the batch's node data into local structure-of-arrays buffers,
//   2. computes all tets in one `#pragma omp simd` loop (branch-free; degenerate tets are
//      flagged and redone by a scalar SVD pass),
//   3. scatters the per-corner results into nodal arrays, tet by tet, corners 0..3 in order.
// The physics comes from policies (material.hpp: the law, a template parameter; growth_law.hpp:
// GrowthKinematics): the kernels hold only the element geometry (A, M = A0^-1 G^-1, F, cof F,
// the branch test) and the assembly. The bodies live in elem_kernels.inl, compiled three times
// by solver.cpp: for baseline x86-64, AVX2 and AVX-512 (chosen at run time). None of the
// builds contracts a*b+c into FMA, so all give the same bits.
#include <cstddef>

#include "kernels/growth_law.hpp"
#include "kernels/material.hpp"
#include "kernels/schedule.hpp"
#include "kernels/types.hpp"

namespace cf {

inline constexpr index_t kElemBatch = 32;

/// Element arrays (schedule order; layouts as in solver.hpp).
struct ElemArrays {
  const index_t* tets;  ///< T x 4
  const real_t* a0inv;  ///< 9 x T component-major
  const real_t* v0;     ///< T
  const real_t* nrm;    ///< 3 x T component-major
  const real_t* ybar;   ///< T
  const real_t* grbar;  ///< T
  real_t* g;            ///< T, written by the volume kernel
  real_t* gm;           ///< T, written by the volume kernel
  std::size_t T;        ///< number of tets (component stride)
  /// T alpha multipliers of a regional growth map (growth_law.hpp), or nullptr without a map:
  /// the solver then selects the volume kernel that never reads it.
  const real_t* alpha_scale = nullptr;
};

/// The physics of one evaluation, the same for every tet: the law's parameters, mu(gm) and
/// the growth kinematics at time t.
struct ElemPhysics {
  MaterialParams material;
  ShearModulus mu;
  GrowthKinematics growth;
};

/// Forces of one degenerate/inverted tet (SVD branch) under `law`. A: current edge matrix,
/// Ai: A0^-1, n: growth normal; writes out12 = [f0 f1 f2 f3] (12 values, node-major).
/// Compiled once (baseline ISA, kernels/inverted_branch.cpp) for every law.
template <class Law>
void inverted_forces_for_elem(const Law& law, const ShearModulus& mu, const GrowthKinematics& growth, const Mat3& A,
                              const Mat3& Ai, const Vec3& n, real_t g, real_t gm, real_t v0, real_t Ja, real_t* out12);

}  // namespace cf
