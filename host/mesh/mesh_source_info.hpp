#pragma once
// Where each node/tet of a TetMesh came from in its file, so validation errors can name the
// file line and the id the file uses (Gmsh element tags may differ from positions).
// Filled by the mesh readers (host/io) and consumed by validate_tet_mesh (defined in
// host/mesh/tet_mesh.cpp, which it extends): a mesh type, so host/mesh never includes host/io.
#include <vector>

#include "host/mesh/tet_mesh.hpp"

namespace cf {

/// Per-entity provenance; any vector may be empty (= unknown).
///   node_line #N  1-based file line of each node's record (0 = unknown)
///   tet_line  #T  1-based file line of each tet's record
///   node_tag  #N  id the file uses for the node (empty: position + 1)
///   tet_tag   #T  id the file uses for the tet (empty: position + 1)
struct MeshSourceInfo {
  std::vector<long> node_line, tet_line;
  std::vector<long long> node_tag, tet_tag;
};

/// validate_tet_mesh, with messages that name "<file>:<line>:" and the file's ids.
ValidateReport validate_tet_mesh(TetMesh& mesh, const ValidateOptions& opt, const MeshSourceInfo& info);

}  // namespace cf
