#pragma once
// Snapshot export (`cortexfold export`, docs/export.md): one surface per time step in the
// formats that other tools open, named <stem>_step<N>.<ext> in one folder.
//   gifti  <stem>_step<N>.surf.gii (NIFTI_INTENT_POINTSET float32 + TRIANGLE, GeometricType
//          Anatomical, AnatomicalStructurePrimary/Secondary from ExportGifti), when the frame
//          has textures <stem>_step<N>.shape.gii (one array each, named by the texture, with
//          its intent), and when it has a sphere map <stem>_step<N>.sphere.surf.gii
//          (GeometricType Spherical) -- nibabel, Connectome Workbench, FreeSurfer
//   vtu    <stem>_step<N>.vtu (VTK XML UnstructuredGrid of triangles, base64 binary float64,
//          point data = textures and vectors) and <stem>.pvd, the time series (timestep =
//          model time) -- ParaView, VisIt, meshio
//   off    <stem>_step<N>.off (positions %.17g, exact)
//   stl    <stem>_step<N>.stl (binary, float32 positions; no textures)
// and, with `export --volume`, the tet volume: <stem>_step<N>.volume.vtu (VTK XML
// UnstructuredGrid of tetrahedra, base64 binary float64; point data per node, cell data
// "domain" Int32 and per tet fields) and the time series <stem>.volume.pvd.
// Positions and textures are written as given (the caller chooses the units).
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "host/io/mesh_io.hpp"
#include "host/io/surface_formats.hpp"
#include "host/io/surface_io.hpp"
#include "host/mesh/surface_mesh.hpp"

namespace cf {

enum class ExportFormat { Gifti, Vtu, Off, Stl, Xdmf };

/// "gifti,vtu" -> {Gifti, Vtu} (order kept, duplicates dropped; names: gifti, vtu, off, stl,
/// xdmf). UsageError naming `option` and the bad entry.
std::vector<ExportFormat> parse_export_formats(const std::string& list, const std::string& option);
const char* export_format_name(ExportFormat f);

/// GIFTI metadata of an export (Connectome Workbench reads both names; without them it shows
/// the structure and the surface type as "Invalid").
struct ExportGifti {
  /// AnatomicalStructurePrimary (gifti_structure_name spelling, e.g. CortexLeft, Cortex);
  /// empty: omitted.
  std::string structure;
  /// AnatomicalStructureSecondary of the anatomical surface: the simulated surface is the
  /// outer cortical surface, Pial.
  std::string structure_secondary = "Pial";
};

/// One time step of an export.
struct ExportFrame {
  std::int64_t step = 0;
  double t = 0;  ///< model time
  SurfaceMesh surface;
  std::vector<SurfaceTexture> textures;                 ///< per vertex
  std::vector<GiftiIntent> intents;                     ///< one per texture (GIFTI), or empty: Shape for all
  std::vector<std::pair<std::string, MatX3r>> vectors;  ///< per vertex, #V x 3 (VTU only)
  MatX3r sphere;                                        ///< #V x 3 sphere map (GIFTI only); 0 rows: none
  ExportGifti gifti;
};

/// One time step of the tet volume (`export --volume`): mesh.nodes in the output units,
/// mesh.tets and mesh.tet_domain as stored; point_data #N rows, cell_data #T rows.
struct ExportVolumeFrame {
  std::int64_t step = 0;
  double t = 0;  ///< model time
  TetMesh mesh;
  std::vector<MeshField> point_data, cell_data;
};

/// "<dir>/<stem>_step<step><ext>" (ext with its dot, e.g. ".surf.gii").
std::filesystem::path export_file(const std::filesystem::path& dir, const std::string& stem, std::int64_t step,
                                  const std::string& ext);

/// The files write_export_frame writes for `fmt` (without the .pvd), so a caller can check
/// them before any work. `with_textures`: whether the frame has textures (GIFTI .shape.gii);
/// `with_sphere`: whether it has a sphere map (GIFTI .sphere.surf.gii, listed last).
std::vector<std::filesystem::path> export_files(const std::filesystem::path& dir, const std::string& stem,
                                                std::int64_t step, ExportFormat fmt, bool with_textures,
                                                bool with_sphere = false);

/// Writes the frame in one format (Xdmf: nothing here, see host/io/xdmf.hpp); returns the files
/// written. Each file is written atomically.
std::vector<std::filesystem::path> write_export_frame(const ExportFrame& frame, ExportFormat fmt,
                                                      const std::filesystem::path& dir, const std::string& stem);

/// "<dir>/<stem>_step<step>.volume.vtu", the file write_export_volume writes.
std::filesystem::path export_volume_file(const std::filesystem::path& dir, const std::string& stem, std::int64_t step);

/// Writes the volume frame as base64 binary VTU (write_vtu, host/io/vtu.hpp) to
/// export_volume_file; returns that path. UsageError (write_vtu) when a field's length does not
/// fit the mesh. Atomic.
std::filesystem::path write_export_volume(const ExportVolumeFrame& frame, const std::filesystem::path& dir,
                                          const std::string& stem);

/// A triangle surface as VTK XML UnstructuredGrid with base64 binary arrays (UInt64 headers):
/// Points Float64 #V x 3; connectivity Int32, offsets Int64, types UInt8 (5); PointData one
/// Float64 array per texture (#V) and per vector (#V x 3). std::invalid_argument when a texture
/// or vector does not have #V rows. Atomic.
void write_surface_vtu_binary(const SurfaceMesh& s, const std::string& path,
                              const std::vector<SurfaceTexture>& textures,
                              const std::vector<std::pair<std::string, MatX3r>>& vectors);

/// ParaView data collection (.pvd): one DataSet per (time, file), files referenced relative to
/// the .pvd's folder. Atomic.
void write_pvd(const std::filesystem::path& pvd, const std::vector<std::pair<double, std::filesystem::path>>& series);

}  // namespace cf
