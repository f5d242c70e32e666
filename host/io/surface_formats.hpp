#pragma once
// Format-specific surface entry points beyond surface_io.hpp (used by tests and by callers
// that need a choice the generic API does not expose).
#include <string>
#include <vector>

#include "host/io/surface_io.hpp"

namespace cf {

/// Precision of the GIFTI NIFTI_INTENT_POINTSET array. Float32 is what FreeSurfer and
/// Connectome Workbench write (and what write_surface uses); Float64 keeps positions exact.
enum class GiftiPrecision { Float32, Float64 };

/// .surf.gii: POINTSET (#V x 3, RowMajorOrder) + TRIANGLE (#F x 3 int32), Base64Binary,
/// LittleEndian.
void write_gifti_surface(const SurfaceMesh& s, const std::string& path, GiftiPrecision precision);

/// PLY reader that also returns every per-vertex scalar property other than x, y, z
/// (e.g. the textures write_surface stores), in file order.
SurfaceMesh read_ply(const std::string& path, std::vector<SurfaceTexture>* vertex_properties);

/// GIFTI surface reader (read_surface dispatches here for .gii).
SurfaceMesh read_gifti_surface(const std::string& path);

/// GIFTI shape/func file: every data array (Dimensionality 1) with its Name metadata.
std::vector<SurfaceTexture> read_gifti_textures(const std::string& path);

}  // namespace cf
