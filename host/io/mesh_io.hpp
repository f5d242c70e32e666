#pragma once
// Volume-mesh readers and writers. Formats are detected by extension and, for `.mesh`, by
// content (Medit files start with the keyword `MeshVersionFormatted`; Netgen neutral files
// start with a node count).
//
// Every reader error is a DataError whose message starts "<file>:<line>: " and whose kind()
// is one of: "empty", "truncated", "bad-number", "count-mismatch", "index-range",
// "nan-coordinate", "trailing-garbage", "too-large", "unsupported", "bad-format".
// Geometric checks (orientation, degenerate, duplicate, unused nodes) are done by
// validate_tet_mesh (host/mesh/tet_mesh.hpp), which load_tet_mesh calls.
#include <string>
#include <vector>

#include "host/mesh/tet_mesh.hpp"

namespace cf {

enum class MeshFormat { Auto, Netgen, Medit, Gmsh, Vtu };

/// Upper bound on counts a file may declare before anything is allocated: a header claiming
/// more (e.g. 10^12 nodes) is refused with kind "too-large" naming the line.
inline constexpr long long kMaxMeshEntities = 500'000'000LL;

/// Format from extension and first bytes ("Auto" resolves here). Throws DataError
/// "unsupported" when unknown.
MeshFormat detect_mesh_format(const std::string& path);

/// Parses a tet mesh (no geometric validation). 1-based ids in files become 0-based.
TetMesh read_tet_mesh(const std::string& path, MeshFormat fmt = MeshFormat::Auto);

/// read_tet_mesh + validate_tet_mesh.
TetMesh load_tet_mesh(const std::string& path, const ValidateOptions& opt = {});
/// The same, also returning what validation repaired (e.g. the number of reoriented tets).
TetMesh load_tet_mesh(const std::string& path, const ValidateOptions& opt, ValidateReport* report);

/// A named per-node or per-tet scalar or vector field for VTU output.
struct MeshField {
  std::string name;
  int components = 1;        ///< 1 or 3
  std::vector<double> data;  ///< rows * components, row-major
};

/// Writes in the format of `fmt` (Auto: from the extension: .mesh -> Netgen neutral unless
/// medit==true, .vtu -> VTU). Atomic (temp file + rename). Netgen output writes 1-based ids,
/// full precision (%.17g), and the boundary triangles from extract_surface.
void write_tet_mesh(const TetMesh& mesh, const std::string& path, MeshFormat fmt = MeshFormat::Auto,
                    const std::vector<MeshField>& point_data = {}, const std::vector<MeshField>& cell_data = {});

}  // namespace cf
