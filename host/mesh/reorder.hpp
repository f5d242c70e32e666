#pragma once
// Reordering for locality at load: nodes by reverse Cuthill-McKee on the node graph (from a
// pseudo-peripheral start node per component), tets sorted by their smallest new node index
// (ties by the next). node_input_id / tet_input_id are permuted along, so every output keeps
// the input's own ids. Surface triangles in file_triangles are renumbered too.
// Alternative node order (opt-in): a 3D Hilbert space-filling curve over the node coordinates
// (bounding box quantised to 2^21 cells per axis, Skilling's transpose algorithm, ties by the
// input index), with the tets sorted the same way. The order changes the solver's summation
// order, hence the low bits of a run: RCM stays the default.
#include <cstdint>
#include <string>
#include <vector>

#include "host/mesh/tet_mesh.hpp"

namespace cf {

struct ReorderReport {
  size64_t bandwidth_before = 0;  ///< max |i - j| over tet edges
  size64_t bandwidth_after = 0;
};

enum class NodeOrdering { Rcm, Hilbert };

/// "rcm" or "hilbert" -> *out; false for any other name.
bool parse_node_ordering(const std::string& name, NodeOrdering* out);

/// Permutes mesh nodes (RCM, or the Hilbert curve) and tets (by their sorted new node tuple,
/// smallest first) in place.
ReorderReport reorder_for_locality(TetMesh& mesh, NodeOrdering ordering = NodeOrdering::Rcm);

/// Node permutation only: new_of_old[old] = new. Exposed for tests.
std::vector<index_t> rcm_node_order(const TetMesh& mesh);

/// Hilbert-curve node permutation (new_of_old). Exposed for tests.
std::vector<index_t> hilbert_node_order(const TetMesh& mesh);

/// Index along the 3D Hilbert curve of order `bits` (<= 21) of the cell (x, y, z), each in
/// [0, 2^bits): consecutive indices are face-adjacent cells. Exposed for tests.
std::uint64_t hilbert_index_3d(std::uint32_t x, std::uint32_t y, std::uint32_t z, int bits);

}  // namespace cf
