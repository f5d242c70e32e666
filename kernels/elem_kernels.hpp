#pragma once
// Per-batch element kernels of the growth solver (LULESH level 2: loops over a set of tets).
// A batch is up to kElemBatch consecutive tets [e0, e0+nb) in schedule order. Each kernel
//   1. gathers the batch's node data into local structure-of-arrays buffers,
//   2. computes all tets in one `#pragma omp simd` loop (branch-free; degenerate tets are
//      flagged and redone by a scalar SVD pass),
//   3. scatters the per-corner results into nodal arrays, tet by tet, corners 0..3 in order.
// The bodies live in elem_kernels.inl, compiled twice by solver.cpp: for baseline x86-64 and
// for AVX-512 (chosen at run time). Neither build contracts a*b+c into FMA, so both give the
// same bits.
#include <cstddef>

#include "kernels/neo_hookean.hpp"
#include "kernels/types.hpp"

namespace cf {

inline constexpr index_t kElemBatch = 32;

/// Scatter mode of the kernels: plain `+=` (coloured / serial / thread-buffer schedules) or
/// `omp atomic`.
enum ElemScatterMode : int { kScatterDirect = 0, kScatterAtomic = 1 };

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
};

/// Scalars of one evaluation.
struct ElemScalars {
  real_t alpha;      ///< alpha(t)
  real_t Hinv;       ///< 1 / H(t)
  real_t sharpness;  ///< logistic sharpness of gm (10)
  real_t iso;        ///< 1: isotropic growth (G = g I), 0: tangential
  real_t K, eps, mu_gray, mu_white;
};

/// Forces of one degenerate/inverted tet (SVD branch). A: current edge matrix, Ai: A0^-1,
/// n: growth normal; writes out12 = [f0 f1 f2 f3] (12 values, node-major).
void inverted_forces_for_elem(const Mat3& A, const Mat3& Ai, const Vec3& n, real_t g, real_t gm, real_t v0, real_t Ja,
                              const ElemScalars& s, real_t* out12);

}  // namespace cf
