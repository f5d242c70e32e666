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
//
// write_surface_vtu writes a triangle surface (ASCII, written atomically):
//   Points        Float64 #V x 3, "%.17g" (exact round trip)
//   Cells         connectivity Int32 #F*3, offsets Int64 #F, types UInt8 #F (5 = triangle)
//   PointData     one Float64 DataArray per scalar field (#V), then per 3-vector field (#V x 3);
//                 a field whose length is not #V is skipped
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "host/io/mesh_io.hpp"
#include "host/mesh/surface_mesh.hpp"

namespace cf {

enum class VtuEncoding { Ascii, Base64 };

void write_vtu(const TetMesh& mesh, const std::string& path, VtuEncoding encoding,
               const std::vector<MeshField>& point_data = {}, const std::vector<MeshField>& cell_data = {});

void write_surface_vtu(const SurfaceMesh& s, const std::string& path,
                       const std::vector<std::pair<std::string, Eigen::VectorXd>>& scalars,
                       const std::vector<std::pair<std::string, MatX3r>>& vectors);

}  // namespace cf
