#pragma once
// FreeSurfer binary triangle surfaces (lh.pial, lh.white, lh.sphere, ...) and morph files
// (lh.curv, lh.thickness, lh.sulc, lh.area, ...: one value per vertex), in the layout that
// FreeSurfer's utils/mrisurf and nibabel.freesurfer.io read and write. Every number is
// big-endian.
//
// Triangle surface:
//   3 bytes   magic 0xFF 0xFF 0xFE
//   text      the creation line ("created by USER on DATE"), ended by '\n', then one more '\n'
//   int32     #V, int32 #F
//   float32   #V x 3 vertex coordinates (x y z, tkregister "surface RAS", mm)
//   int32     #F x 3 0-based vertex indices
//   optional  volume geometry: int32 tag 20 (or 2, 0, 20), then the text lines
//             "valid = ", "filename = ", "volume = ", "voxelsize = ", "xras = ", "yras = ",
//             "zras = ", "cras = " (FreeSurferVolumeGeometry in surface_io.hpp). Further
//             FreeSurfer tags after it (command lines, ...) are ignored, as nibabel does.
// Morph file, new format:
//   3 bytes   magic 0xFF 0xFF 0xFF
//   int32     #V, int32 #F (the surface's face count; nibabel writes 0), int32 values per
//             vertex (1)
//   float32   #V values
// Morph file, old format (no magic, recognised by its size 6 + 2 #V exactly):
//   3 bytes #V, 3 bytes #F, #V int16 = value x 100.
// FreeSurfer quadrangle surfaces (magic 0xFFFFFD, and the oldest ones with 0xFFFFFF, the
// morph magic) are refused ("unsupported": convert them with mris_convert). The readers' errors are DataError naming
// the file (binary formats: no line) with the kinds of the other readers: "truncated" (counts that need more bytes than
// the file has), "trailing-garbage", "bad-format", "index-range", "nan-coordinate", "nan-value", "count-mismatch"
// (morph file vs surface).
#include <string>
#include <vector>

#include "host/io/surface_io.hpp"

namespace cf {

/// What a file is by its first three bytes: a triangle surface (0xFF 0xFF 0xFE), a
/// new-format morph file (0xFF 0xFF 0xFF, which FreeSurfer's oldest quadrangle surfaces also
/// used; read as a morph file), a quadrangle surface (0xFF 0xFF 0xFD), else None. None also
/// for a path that is not a regular file (never opened) or cannot be read. OldMorph: no magic,
/// but the size is exactly that of an old-format morph file (6 + 2 #V for the #V of its
/// first 3 bytes); callers check it after the known extensions (a text file can fit).
enum class FreeSurferFileKind { None, TriangleSurface, QuadSurface, Morph, OldMorph };
FreeSurferFileKind freesurfer_file_kind(const std::string& path);

/// Reads a FreeSurfer triangle surface. `meta` (may be null) gets the creation line, the
/// volume geometry when present, and what the file name says (freesurfer_name_metadata).
SurfaceMesh read_freesurfer_surface(const std::string& path, SurfaceMetadata* meta = nullptr);

/// Structure, secondary structure and geometric type from a FreeSurfer file name:
/// "lh.*" -> CortexLeft, "rh.*" -> CortexRight; "*pial*" -> Pial, "*white*" -> GrayWhite,
/// "*midthickness*"/"*graymid*" -> MidThickness; "*sphere*" -> Spherical,
/// "*inflated*" -> Inflated (very_inflated -> VeryInflated), other names -> Anatomical.
/// Leaves a field empty when the name says nothing.
void freesurfer_name_metadata(const std::string& path, SurfaceMetadata& meta);

/// Writes a FreeSurfer triangle surface (coordinates rounded to float32, as the format
/// holds them). `create_stamp` is the creation line (no '\n'; empty: "created by cortexfold");
/// `geometry` (may be null) is written after the faces as nibabel's write_geometry does
/// (numbers with 10 significant digits). Atomic. Throws UsageError for a stamp with '\n', a
/// vertex index outside int32, or a geometry head other than {20} or {2, 0, 20}.
void write_freesurfer_surface(const SurfaceMesh& s, const std::string& path,
                              const FreeSurferVolumeGeometry* geometry = nullptr, const std::string& create_stamp = {});

/// A FreeSurfer morph file's values (float32 widened to double; old format: int16 / 100).
struct FreeSurferMorph {
  std::vector<double> values;  ///< #V
  long long faces = 0;         ///< the face count the file states (0 when the writer left it out)
  bool old_format = false;
};

/// Reads a morph file (new or old format). NaN or infinite values are refused ("nan-value",
/// naming the 0-based vertex).
FreeSurferMorph read_freesurfer_morph(const std::string& path);

/// read_freesurfer_morph checked against the surface it belongs to: the value count must be
/// the surface's vertex count ("count-mismatch" naming both files). The texture is named
/// after the file without its hemisphere prefix ("lh.thickness" -> "thickness").
SurfaceTexture read_freesurfer_texture(const std::string& morph_path, const SurfaceMesh& surface);

/// Writes a new-format morph file (values rounded to float32). `faces` is stored in the #F
/// field (FreeSurfer writes the surface's face count; nibabel 0). Atomic. Throws UsageError
/// for a non-finite value or more values than int32 counts.
void write_freesurfer_morph(const std::vector<double>& values, const std::string& path, long long faces = 0);

}  // namespace cf
