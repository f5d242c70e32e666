#pragma once
// Reordering for locality at load: nodes by reverse Cuthill-McKee on the node graph (from a
// pseudo-peripheral start node per component), tets sorted by their smallest new node index
// (ties by the next). node_input_id / tet_input_id are permuted along, so every output keeps
// the input's own ids. Surface triangles in file_triangles are renumbered too.
#include <vector>

#include "host/mesh/tet_mesh.hpp"

namespace cf {

struct ReorderReport {
  size64_t bandwidth_before = 0;  ///< max |i - j| over tet edges
  size64_t bandwidth_after = 0;
};

/// Permutes mesh nodes (RCM) and tets (by min node) in place.
ReorderReport reorder_for_locality(TetMesh& mesh);

/// Node permutation only: new_of_old[old] = new. Exposed for tests.
std::vector<index_t> rcm_node_order(const TetMesh& mesh);

}  // namespace cf
