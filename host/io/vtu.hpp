#pragma once
// VTK XML UnstructuredGrid (.vtu) writer with a choice of encoding (write_tet_mesh uses
// Base64: exact float64 and compact). Layout written:
//   Points        Float64 #N x 3
//   Cells         connectivity Int32 #T*4 (0-based), offsets Int64 #T, types UInt8 #T (10 = tet)
//   PointData     one DataArray per point field (Float64, #N x components)
//   CellData      "domain" Int32 #T (TetMesh::tet_domain; omitted when a cell field is named so)
//                 then one Float64 DataArray per cell field (#T x components)
// Binary arrays are inline base64 with a UInt64 byte-count header, header and data encoded
// separately (no compression), as meshio writes and ParaView reads.
#include <string>
#include <vector>

#include "host/io/mesh_io.hpp"

namespace cf {

enum class VtuEncoding { Ascii, Base64 };

void write_vtu(const TetMesh& mesh, const std::string& path, VtuEncoding encoding,
               const std::vector<MeshField>& point_data = {}, const std::vector<MeshField>& cell_data = {});

}  // namespace cf
