#pragma once
// Triangle-surface readers and writers: OFF, STL (ASCII and binary), PLY (ASCII and binary
// little-endian), GIFTI (.gii / .surf.gii, ASCII or base64[-gzip] data arrays), FreeSurfer
// binary triangle surfaces (lh.pial, lh.white, lh.sphere, ...: any name, recognised by the
// magic number 0xFFFFFE; host/io/freesurfer.hpp), and the surface of a tet mesh file
// (.mesh/.msh/.vtu: extracted with extract_surface).
// Errors are DataError with "<file>:<line>: " (line where the format has lines) as for
// mesh_io.hpp. STL has no shared vertices: the reader welds exactly-equal positions.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "host/mesh/surface_mesh.hpp"

namespace cf {

enum class SurfaceFormat { Auto, Off, Stl, Ply, Gifti, VolumeMesh, FreeSurfer };

/// The format of a surface file: by extension (.off .stl .ply .gii .mesh .msh .vtu); a file
/// whose first three bytes are the FreeSurfer triangle magic 0xFF 0xFF 0xFE is FreeSurfer
/// whatever its name (except .stl, whose 80-byte binary header is free text). A path that
/// does not exist is judged by its extension only. Throws DataError "unsupported" naming the
/// accepted formats otherwise (and, for a FreeSurfer morph/quadrangle file, saying what it is).
SurfaceFormat detect_surface_format(const std::string& path);

/// Reads a surface. No orientation/manifold checks here (the analysis does those).
SurfaceMesh read_surface(const std::string& path, SurfaceFormat fmt = SurfaceFormat::Auto);

/// FreeSurfer volume geometry: the block after the faces of a FreeSurfer surface file (tag
/// ints `head` = {20}, or {2, r, 20} where 2 is FreeSurfer's "use real RAS" tag with value r,
/// then text lines "valid = ...", "filename = ...", "volume = nx ny nz", "voxelsize = ...",
/// "xras = ...", "yras = ...", "zras = ...", "cras = ..."; nibabel's
/// read_geometry(read_metadata=True) names them the same). Surface coordinates are
/// tkregister (surface) RAS in mm, unless r = 1 (scanner RAS already); scanner RAS =
/// surface RAS + cras (for the conformed volumes FreeSurfer makes, as
/// `mris_convert --to-scanner` applies).
struct FreeSurferVolumeGeometry {
  std::vector<std::int32_t> head{20};
  std::string valid = "1  # volume info valid";
  std::string filename;
  std::array<long long, 3> volume{};
  std::array<double, 3> voxelsize{}, xras{}, yras{}, zras{}, cras{};
};

/// What a surface file says about its anatomy and frame beyond V and F (read_surface with a
/// SurfaceMetadata* fills it; empty strings = not stated). Exports use it to write the
/// surface back in the input's frame and with its structure.
struct SurfaceMetadata {
  SurfaceFormat format = SurfaceFormat::Auto;  ///< the format that was read
  /// GIFTI AnatomicalStructurePrimary (CortexLeft, CortexRight, Cerebellum, ...): from the
  /// GIFTI file's or its POINTSET array's metadata; for FreeSurfer from the lh./rh. file name.
  std::string structure_primary;
  /// GIFTI AnatomicalStructureSecondary (Pial, GrayWhite, MidThickness); FreeSurfer: from
  /// the name (pial, white, midthickness/graymid).
  std::string structure_secondary;
  /// GIFTI GeometricType (Anatomical, Inflated, Spherical, ...); FreeSurfer: from the name
  /// (sphere*: Spherical, inflated: Inflated, else Anatomical).
  std::string geometric_type;
  /// GIFTI POINTSET CoordinateSystemTransformMatrix (read, never applied to V, as nibabel).
  std::string data_space, transformed_space;
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity();
  bool has_transform = false;
  /// FreeSurfer: the creation line after the magic ("created by NAME on DATE").
  std::string create_stamp;
  /// FreeSurfer: the volume geometry block, when the file has one.
  std::optional<FreeSurferVolumeGeometry> volume_geometry;
  /// Offset from the file's coordinates to scanner RAS (mm): FreeSurfer cras when the
  /// volume geometry is present and the coordinates are surface RAS (head not {2, 1, 20}),
  /// else 0.
  std::array<double, 3> ras_offset() const {
    const bool real_ras = volume_geometry && volume_geometry->head.size() == 3 && volume_geometry->head[1] == 1;
    return volume_geometry && !real_ras ? volume_geometry->cras : std::array<double, 3>{0, 0, 0};
  }
};

/// read_surface that also returns the file's metadata (`meta` may be null).
SurfaceMesh read_surface(const std::string& path, SurfaceMetadata* meta, SurfaceFormat fmt = SurfaceFormat::Auto);

/// A per-vertex scalar texture (written as PLY vertex properties, GIFTI shape arrays).
struct SurfaceTexture {
  std::string name;
  std::vector<double> values;  ///< #V
};

/// Writes by extension (.off, .stl (binary), .ply (binary little-endian), .gii/.surf.gii
/// (GeometricType Anatomical; for structure and frame use write_gifti_surface with
/// GiftiSurfaceOptions, surface_formats.hpp)). Atomic. Textures go into PLY vertex
/// properties; for GIFTI, use write_gifti_textures. FreeSurfer files have no extension: use
/// write_freesurfer_surface (freesurfer.hpp).
void write_surface(const SurfaceMesh& s, const std::string& path, const std::vector<SurfaceTexture>& textures = {});

/// GIFTI functional/shape file (.func.gii/.shape.gii) with one NIFTI_INTENT_SHAPE array per
/// texture (Float32, Name metadata = texture name), readable by nibabel and Connectome
/// Workbench. For the structure and other intents use the GiftiTextureOptions overload
/// (surface_formats.hpp).
void write_gifti_textures(const std::vector<SurfaceTexture>& textures, const std::string& path);

}  // namespace cf
