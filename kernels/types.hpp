#pragma once
// Scalar and index types shared by the solver kernels and the host layer.
// (LULESH habit: one place that fixes precision and index width.)
#include <cstdint>
#include <limits>

namespace cf {

/// Floating-point type of every state array. double: the determinism and finite-difference
/// tests compare at 1e-14 and the explicit solver runs 10^4-10^5 steps.
using real_t = double;

/// Index of a node, element, surface vertex or face inside one array. 32 bits: a 10^7-tet mesh
/// has ~2*10^6 nodes and 4*10^7 tet-corner entries, far below 2^31; halving index storage
/// matters for the <= 300 bytes/tet budget. Products of counts use int64_t (`size64_t`).
using index_t = std::int32_t;
using size64_t = std::int64_t;

inline constexpr index_t kInvalidIndex = -1;

/// For the scalar functions of the physics policies (material laws, growth kinematics) that the
/// `omp simd` element loops call: they must be inlined before GCC's vectoriser runs, which its
/// early inliner does not guarantee for a call it rates as cold.
#define CF_SIMD_INLINE [[gnu::always_inline]] inline

/// A typed index (geometry-central habit): NodeId, SurfVertId, SurfFaceId and TetId are
/// distinct types, so a surface-vertex index cannot be used where a volume-node index is
/// expected. `.v` is the raw 0-based value for array access in kernels.
template <class Tag>
struct TypedIndex {
  index_t v = kInvalidIndex;
  constexpr TypedIndex() = default;
  constexpr explicit TypedIndex(index_t value) : v(value) {}
  constexpr bool valid() const { return v >= 0; }
  constexpr auto operator<=>(const TypedIndex&) const = default;
};

struct NodeTag {};
struct TetTag {};
struct SurfVertTag {};
struct SurfFaceTag {};
using NodeId = TypedIndex<NodeTag>;          ///< volume-mesh node (0-based, internal order)
using TetId = TypedIndex<TetTag>;            ///< tetrahedron (0-based, internal order)
using SurfVertId = TypedIndex<SurfVertTag>;  ///< vertex of an extracted or loaded surface
using SurfFaceId = TypedIndex<SurfFaceTag>;  ///< triangle of a surface

}  // namespace cf
