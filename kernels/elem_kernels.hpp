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

/// Packed read-only per-tet data (AoSoA): tets are grouped in tiles of kElemBatch consecutive
/// tets (schedule order); a tile holds kPackComps component rows of kElemBatch doubles, so one
/// batch reads ONE contiguous stream of kPackComps * kElemBatch doubles:
///   pack[(e / B) * kPackComps * B + c * B + e % B],  B = kElemBatch, component c:
///   0..8   (A0^-1)_{rc} at c = 3 r + c', A0 = [X1-X0, X2-X0, X3-X0]
///   9..11  growth normal n_e (unit)
///   12     rest volume V0 = det(A0)/6
///   13     ybar (mean depth of the 4 nodes)
///   14     grbar (mean core mask of the 4 nodes)
/// The last tile is padded (padding: A0^-1 = I, n = e_z, V0 = 0, never read by a kernel).
inline constexpr int kPackComps = 15;
inline constexpr int kPackA0inv = 0, kPackN = 9, kPackV0 = 12, kPackYbar = 13, kPackGrbar = 14;
inline constexpr std::size_t kPackTile = static_cast<std::size_t>(kPackComps) * kElemBatch;

/// Element arrays (schedule order). A batch [e0, e0+nb) must lie inside one tile.
struct ElemArrays {
  const index_t* tets;  ///< T x 4
  const real_t* pack;   ///< ceil(T / kElemBatch) tiles of kPackTile doubles (layout above)
  std::size_t T;        ///< number of tets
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
void inverted_forces_for_elem(const Mat3& A, const Mat3& Ai, const Vec3& n, real_t g, real_t gm, real_t v0,
                              real_t Ja, const ElemScalars& s, real_t* out12);

}  // namespace cf
