#pragma once
// The length unit of a tet mesh file's coordinates, where the format can carry it. Tet mesh
// formats fix no unit; `cortexfold mesh from-surface` records the unit of the surface it meshed
// (mm for GIFTI and FreeSurfer surfaces) and `cortexfold simulate` takes it as the default of
// --input-units. The record is the text "cortexfold-length-unit: <unit>" (unit mm, m or um) in a
// place every reader of the format skips:
//   Medit .mesh   a comment line "# cortexfold-length-unit: mm" at the top (Medit, gmsh, meshio
//                 and cortexfold skip '#' comments)
//   Gmsh .msh     a $Comments section after $MeshFormat (gmsh and cortexfold skip sections they
//                 do not know)
//   VTU .vtu      an XML comment "<!-- cortexfold-length-unit: mm -->" after the XML declaration
//   Netgen neutral .mesh: none (the format has no comments: Netgen's, Tallinen's and cortexfold's
//                 readers refuse any extra line), so such a mesh says nothing about its unit.
#include <string>

#include "host/io/mesh_io.hpp"

namespace cf {

/// Whether `fmt` (not Auto) can carry a unit record.
bool mesh_format_records_units(MeshFormat fmt);

/// Inserts the unit record into the mesh file at `path`, written in format `fmt` by
/// write_tet_mesh (rewritten atomically). `units` must be mm, m or um (std::invalid_argument
/// otherwise); nothing is done for a format without a record (Netgen) -- returns false then.
bool record_mesh_units(const std::string& path, MeshFormat fmt, const std::string& units);

/// The unit a mesh file records in its first 64 KiB ("mm", "m", "um"), "" when it records
/// none (or the file cannot be read: the mesh reader reports that). DataError "bad-format"
/// naming the file and line when the record names another unit.
std::string mesh_file_units(const std::string& path);

}  // namespace cf
