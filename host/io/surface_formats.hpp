#pragma once
// Format-specific surface entry points beyond surface_io.hpp (used by tests and by callers
// that need a choice the generic API does not expose).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "host/io/surface_io.hpp"

namespace cf {

/// Precision of the GIFTI NIFTI_INTENT_POINTSET array. Float32 is what FreeSurfer and
/// Connectome Workbench write (and what write_surface uses); Float64 keeps positions exact.
enum class GiftiPrecision { Float32, Float64 };

/// GIFTI GeometricType values (GIFTI 1.0 standard, appendix; Workbench's names).
/// Anatomical: the surface in its real shape (pial, white, mid-thickness, a simulated
/// cortex); Spherical: a sphere map (e.g. lh.sphere, the spectral sphere of an analysis).
enum class GiftiGeometricType {
  Anatomical,
  Reconstruction,
  Inflated,
  VeryInflated,
  Spherical,
  SemiSpherical,
  Ellipsoid,
  Flat,
  Hull
};
/// The standard spelling ("Anatomical", "Spherical", ...).
const char* gifti_geometric_type_name(GiftiGeometricType t);

/// The AnatomicalStructurePrimary spelling for `name`: a GIFTI standard or Connectome
/// Workbench structure name (CortexLeft, CortexRight, Cortex, Cerebellum, CerebellumLeft,
/// CerebellumRight, HippocampusLeft, HippocampusRight, BrainStem, ..., and the standard's
/// CortexRightAndLeft and Head, which Workbench 1.5 shows as "Invalid"; case-insensitive) or
/// a hemisphere alias (left, lh, l: CortexLeft; right, rh, r: CortexRight; both: Cortex, the
/// name Workbench reads for both hemispheres). Throws UsageError listing the accepted names.
std::string gifti_structure_name(const std::string& name);

/// Options of write_gifti_surface. Defaults: Float32 positions, GeometricType Anatomical,
/// no structure, coordinate system NIFTI_XFORM_UNKNOWN -> NIFTI_XFORM_UNKNOWN (identity).
struct GiftiSurfaceOptions {
  GiftiPrecision precision = GiftiPrecision::Float32;
  /// AnatomicalStructurePrimary (gifti_structure_name spelling; checked); empty: omitted.
  /// Written in the file's and in the POINTSET array's metadata (Workbench reads either).
  std::string structure;
  /// AnatomicalStructureSecondary (Pial, GrayWhite, MidThickness; free text); empty: omitted
  /// (Workbench then shows "Surface Type (Secondary): Invalid"; the outer cortical surface,
  /// as simulated, is Pial).
  std::string structure_secondary;
  GiftiGeometricType geometric_type = GiftiGeometricType::Anatomical;
  /// POINTSET CoordinateSystemTransformMatrix: the space the coordinates are in and the one
  /// `transform` maps them to (NIFTI_XFORM_UNKNOWN, NIFTI_XFORM_SCANNER_ANAT,
  /// NIFTI_XFORM_ALIGNED_ANAT, NIFTI_XFORM_TALAIRACH, NIFTI_XFORM_MNI_152). Set both to
  /// NIFTI_XFORM_SCANNER_ANAT with the identity when the coordinates are scanner RAS in mm
  /// (the input's frame is known).
  std::string data_space = "NIFTI_XFORM_UNKNOWN";
  std::string transformed_space = "NIFTI_XFORM_UNKNOWN";
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity();
};

/// .surf.gii: POINTSET (#V x 3, RowMajorOrder) + TRIANGLE (#F x 3 int32), Base64Binary,
/// LittleEndian, with the options' metadata. Atomic. Throws UsageError for a structure
/// name or space that GIFTI does not define.
void write_gifti_surface(const SurfaceMesh& s, const std::string& path, const GiftiSurfaceOptions& options);
/// Same with default options and the given precision.
void write_gifti_surface(const SurfaceMesh& s, const std::string& path, GiftiPrecision precision);

/// Intent of a texture data array. Shape: a geometric measure of the surface (curvature,
/// sulcal depth, thickness; Workbench .shape.gii); None: any other per-vertex value
/// (.func.gii, e.g. a growth field or a displacement magnitude); Normal: a value drawn from
/// a normal distribution (z-scores).
enum class GiftiIntent { Shape, None, Normal };
/// "NIFTI_INTENT_SHAPE", "NIFTI_INTENT_NONE", "NIFTI_INTENT_NORMAL".
const char* gifti_intent_name(GiftiIntent i);

/// Options of write_gifti_textures. Defaults: no structure, every array NIFTI_INTENT_SHAPE.
struct GiftiTextureOptions {
  /// AnatomicalStructurePrimary of the file (as GiftiSurfaceOptions::structure); empty:
  /// omitted (Workbench then shows the structure as Invalid: give it for Workbench).
  std::string structure;
  /// One intent per texture, or empty for Shape everywhere.
  std::vector<GiftiIntent> intents;
};

/// .shape.gii / .func.gii: one Float32 array (Dim0 = #V) per texture with its Name
/// metadata (omitted for an empty name) and intent. Atomic. Throws UsageError when the
/// textures differ in length or `intents` has another size than `textures`.
void write_gifti_textures(const std::vector<SurfaceTexture>& textures, const std::string& path,
                          const GiftiTextureOptions& options);

/// PLY reader that also returns every per-vertex scalar property other than x, y, z
/// (e.g. the textures write_surface stores), in file order.
SurfaceMesh read_ply(const std::string& path, std::vector<SurfaceTexture>* vertex_properties);

/// GIFTI surface reader (read_surface dispatches here for .gii). `meta` (may be null) gets
/// AnatomicalStructurePrimary/Secondary and GeometricType (from the POINTSET array's
/// metadata, else the file's) and the POINTSET coordinate system.
SurfaceMesh read_gifti_surface(const std::string& path, SurfaceMetadata* meta = nullptr);

/// What read_gifti_textures reports of each array beyond its values.
struct GiftiTextureInfo {
  std::string intent;  ///< e.g. "NIFTI_INTENT_SHAPE"
};

/// GIFTI shape/func file: every data array (Dimensionality 1) with its Name metadata.
/// `info` (may be null) gets one entry per returned texture; `structure` (may be null) the
/// file's AnatomicalStructurePrimary (empty when absent).
std::vector<SurfaceTexture> read_gifti_textures(const std::string& path, std::vector<GiftiTextureInfo>* info = nullptr,
                                                std::string* structure = nullptr);

}  // namespace cf
