#pragma once
// The host-side volume mesh. Readers fill it; `validate_tet_mesh` makes it safe to use;
// `reorder_for_locality` permutes it while keeping the input ids.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "kernels/types.hpp"

namespace cf {

using MatX3r = Eigen::Matrix<real_t, Eigen::Dynamic, 3, Eigen::RowMajor>;
using MatX3i = Eigen::Matrix<index_t, Eigen::Dynamic, 3, Eigen::RowMajor>;
using MatX4i = Eigen::Matrix<index_t, Eigen::Dynamic, 4, Eigen::RowMajor>;

/// A tetrahedral mesh.
///   nodes          #N x 3   node positions (input units until normalised)
///   tets           #T x 4   0-based node indices; after validation every tet has positive
///                           signed volume det[x1-x0, x2-x0, x3-x0]/6 > 0
///   tet_domain     #T       sub-domain id from the file (1 where the format has none)
///   file_triangles #B x 3   boundary triangles as listed in the file (0-based; may be empty),
///                           kept only to be checked against the derived surface
///   node_input_id  #N       0-based position of each node in the input file; every output
///                           that names nodes uses these ids (identity until reordering)
///   tet_input_id   #T       0-based position of each tet in the input file
struct TetMesh {
  MatX3r nodes;
  MatX4i tets;
  std::vector<int> tet_domain;
  MatX3i file_triangles;
  std::vector<index_t> node_input_id;
  std::vector<index_t> tet_input_id;
  std::string source;  ///< path it was read from (for messages), or a generator description

  index_t num_nodes() const { return static_cast<index_t>(nodes.rows()); }
  index_t num_tets() const { return static_cast<index_t>(tets.rows()); }
  /// Fills node_input_id / tet_input_id with the identity (readers call this).
  void reset_input_ids();
};

/// Signed volume det[b-a, c-a, d-a]/6 of one tet (positive when d lies on the side of
/// triangle (a,b,c) that its right-hand normal (b-a)x(c-a) points to).
real_t signed_tet_volume(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                         const Eigen::Vector3d& d);

/// Options of validate_tet_mesh.
struct ValidateOptions {
  /// Tets with |V| <= rel_min_volume * mean|V| are rejected as degenerate (element id named).
  real_t rel_min_volume = 1e-10;
  /// Nodes referenced by no tet: rejected (true) or allowed (false, e.g. when reading a
  /// Medit file that also stores edge/vertex entities).
  bool reject_unused_nodes = true;
  /// Reorient tets with negative volume by swapping their last two indices (the shipped
  /// Tallinen meshes are all negative in file order). false: negative volume is an error.
  bool fix_orientation = true;
};

/// Result summary of validation (what was repaired).
struct ValidateReport {
  index_t reoriented = 0;  ///< tets whose last two indices were swapped
};

/// Checks a freshly read mesh and makes every tet positive. Throws DataError (naming `source`
/// and the element/node) for: empty mesh, index out of range, repeated node in a tet, NaN/Inf
/// coordinate, zero/near-zero volume, duplicate tets (same node set), unused nodes.
ValidateReport validate_tet_mesh(TetMesh& mesh, const ValidateOptions& opt = {});

}  // namespace cf
