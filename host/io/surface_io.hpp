#pragma once
// Triangle-surface readers and writers: OFF, STL (ASCII and binary), PLY (ASCII and binary
// little-endian), GIFTI (.gii / .surf.gii, ASCII or base64[-gzip] data arrays), and the
// surface of a tet mesh file (.mesh/.msh/.vtu: extracted with extract_surface).
// Errors are DataError with "<file>:<line>: " (line where the format has lines) as for
// mesh_io.hpp. STL has no shared vertices: the reader welds exactly-equal positions.
#include <string>
#include <vector>

#include "host/mesh/surface_mesh.hpp"

namespace cf {

enum class SurfaceFormat { Auto, Off, Stl, Ply, Gifti, VolumeMesh };

SurfaceFormat detect_surface_format(const std::string& path);

/// Reads a surface. No orientation/manifold checks here (the analysis does those).
SurfaceMesh read_surface(const std::string& path, SurfaceFormat fmt = SurfaceFormat::Auto);

/// A per-vertex scalar texture (written as PLY vertex properties, GIFTI shape arrays).
struct SurfaceTexture {
  std::string name;
  std::vector<double> values;  ///< #V
};

/// Writes by extension (.off, .stl (binary), .ply (binary little-endian), .gii/.surf.gii).
/// Atomic. Textures go into PLY vertex properties; for GIFTI, use write_gifti_textures.
void write_surface(const SurfaceMesh& s, const std::string& path, const std::vector<SurfaceTexture>& textures = {});

/// GIFTI functional/shape file (.func.gii/.shape.gii) with one NIFTI_INTENT_SHAPE array per
/// texture, readable by nibabel and Connectome Workbench.
void write_gifti_textures(const std::vector<SurfaceTexture>& textures, const std::string& path);

}  // namespace cf
