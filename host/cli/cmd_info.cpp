// `cortexfold info FILE`: what a mesh or surface file holds, checked.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <memory>

#include "host/cli/commands.hpp"
#include "host/core/error.hpp"
#include "host/io/freesurfer.hpp"
#include "host/io/mesh_io.hpp"
#include "host/io/surface_io.hpp"
#include "host/mesh/normalize.hpp"
#include "host/mesh/quality.hpp"
#include "host/mesh/surface_mesh.hpp"

namespace cf::cli {
namespace {

struct InfoOptions {
  std::string path;
};

bool is_volume_mesh(const std::string& path) {
  auto ext = std::filesystem::path(path).extension().string();
  return ext == ".mesh" || ext == ".msh" || ext == ".vtu";
}

void print_bbox(const MatX3r& X, const char* units) {
  Eigen::RowVector3d lo = X.colwise().minCoeff(), hi = X.colwise().maxCoeff();
  fmt::print(
      "bounding box ({}): [{:.6g}, {:.6g}] x [{:.6g}, {:.6g}] x [{:.6g}, {:.6g}]  extent {:.6g} x {:.6g} x {:.6g}\n",
      units, lo(0), hi(0), lo(1), hi(1), lo(2), hi(2), hi(0) - lo(0), hi(1) - lo(1), hi(2) - lo(2));
}

void info_volume(const std::string& path) {
  ValidateReport vr;
  TetMesh mesh = load_tet_mesh(path, ValidateOptions{}, &vr);
  const index_t listed = static_cast<index_t>(mesh.file_triangles.rows());
  TetSurface surf = extract_surface(mesh);
  fmt::print("file: {}\n", path);
  fmt::print("nodes: {}  tetrahedra: {}  (reoriented to positive volume: {})\n", mesh.num_nodes(), mesh.num_tets(),
             vr.reoriented);
  fmt::print("surface: {} vertices, {} triangles (closed, oriented outward{})\n", surf.surface.num_vertices(),
             surf.surface.num_faces(),
             listed > 0 ? fmt::format("; matches the {} triangles listed in the file", listed) : "");
  print_bbox(mesh.nodes, "input units");
  const real_t vt = total_tet_volume(mesh), vs = enclosed_volume(surf.surface);
  fmt::print("volume: {:.10g} (sum of tets), {:.10g} (enclosed by surface), relative difference {:.2e}\n", vt, vs,
             std::abs(vt - vs) / vt);
  fmt::print("surface area: {:.10g}\n", surface_area(surf.surface));
  Normalization nz = compute_normalization(mesh.nodes);
  fmt::print("normalisation: centre ({:.6g}, {:.6g}, {:.6g}), scale {:.6g} (x' = (x - c)/s)\n", nz.center(0),
             nz.center(1), nz.center(2), nz.scale);
  TetMesh norm = mesh;
  normalize_mesh(norm);
  MeshQuality q = compute_mesh_quality(norm);
  // Tet numbers are 1-based in file order (info does not reorder).
  fmt::print(
      "quality: min dihedral {:.3f} deg (tet {}), radius ratio min {:.4f} (tet {}) mean {:.4f}, "
      "min altitude {:.4g} (tet {}, normalised units)\n",
      q.min_dihedral_deg, q.min_dihedral_tet + 1, q.min_radius_ratio, q.worst_tet + 1, q.mean_radius_ratio,
      q.min_altitude, q.min_altitude_tet + 1);
  fmt::print("radius-ratio histogram (0..1 in 10 bins): {}\n", fmt::join(q.radius_ratio_hist, " "));
  fmt::print("min-dihedral histogram (0..90 deg by 10): {}\n", fmt::join(q.dihedral_hist, " "));
  fmt::print("estimated spacing a (normalised, (mean + min surface edge)/2): {:.6g}\n", estimate_spacing(norm));
}

// What the file says about anatomy and frame (GIFTI metadata, FreeSurfer creation line and
// volume geometry) and, for a FreeSurfer surface, the morph files of its hemisphere next to it.
void print_surface_metadata(const std::string& path, const SurfaceMetadata& m, index_t nv) {
  if (m.format == SurfaceFormat::FreeSurfer) fmt::print("format: FreeSurfer triangle surface ({})\n", m.create_stamp);
  if (!m.structure_primary.empty() || !m.structure_secondary.empty() || !m.geometric_type.empty()) {
    fmt::print("anatomy: structure {}, secondary {}, geometric type {}\n",
               m.structure_primary.empty() ? "-" : m.structure_primary,
               m.structure_secondary.empty() ? "-" : m.structure_secondary,
               m.geometric_type.empty() ? "-" : m.geometric_type);
  }
  if (m.has_transform) {
    fmt::print("coordinate system: {} -> {}{}\n", m.data_space, m.transformed_space,
               m.transform.isIdentity(0.0) ? " (identity)" : " (not applied)");
  }
  if (const auto& g = m.volume_geometry) {
    fmt::print("volume geometry: valid = {}; filename = {}; volume {} x {} x {}; voxel size {:.6g} x {:.6g} x {:.6g}\n",
               g->valid, g->filename, g->volume[0], g->volume[1], g->volume[2], g->voxelsize[0], g->voxelsize[1],
               g->voxelsize[2]);
    const auto o = m.ras_offset();
    fmt::print("RAS offset (cras; scanner RAS = file coordinates + offset): ({:.10g}, {:.10g}, {:.10g}) mm\n", o[0],
               o[1], o[2]);
  }
  if (m.format != SurfaceFormat::FreeSurfer) return;
  const std::filesystem::path p(path);
  const std::string name = p.filename().string();
  if (name.size() < 4 || (name.rfind("lh.", 0) != 0 && name.rfind("rh.", 0) != 0)) return;
  const std::filesystem::path dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  std::vector<std::string> morphs;
  std::error_code ec;
  for (const auto& de : std::filesystem::directory_iterator(dir, ec))
    if (de.path().filename().string().rfind(name.substr(0, 3), 0) == 0 &&
        freesurfer_file_kind(de.path().string()) == FreeSurferFileKind::Morph)
      morphs.push_back(de.path().string());
  std::sort(morphs.begin(), morphs.end());
  for (const std::string& f : morphs) {
    try {
      const FreeSurferMorph mo = read_freesurfer_morph(f);
      const bool fits = static_cast<index_t>(mo.values.size()) == nv;
      fmt::print("morph file: {} ({} values{})\n", f, mo.values.size(),
                 fits ? ", one per vertex" : fmt::format(", NOT one per vertex of the {} of this surface", nv));
    } catch (const DataError& e) {
      fmt::print("morph file: {} (unreadable: {})\n", f, e.what());
    }
  }
}

// A new-format morph file (magic), or an old-format one (no magic) whose name has none of the
// surface extensions.
bool is_freesurfer_morph(const std::string& path) {
  const FreeSurferFileKind k = freesurfer_file_kind(path);
  if (k == FreeSurferFileKind::Morph) return true;
  if (k != FreeSurferFileKind::OldMorph) return false;
  try {
    (void)detect_surface_format(path);
    return false;
  } catch (const DataError&) {
    return true;
  }
}

void info_morph(const std::string& path) {
  const FreeSurferMorph m = read_freesurfer_morph(path);
  fmt::print("file: {}\n", path);
  fmt::print("FreeSurfer morph file ({} format): {} values (one per vertex), face count {}\n",
             m.old_format ? "old" : "new", m.values.size(), m.faces);
  if (m.values.empty()) return;
  double lo = m.values[0], hi = m.values[0], sum = 0;
  for (const double v : m.values) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    sum += v;
  }
  fmt::print("min {:.6g}  max {:.6g}  mean {:.6g}\n", lo, hi, sum / static_cast<double>(m.values.size()));
}

void info_surface(const std::string& path) {
  SurfaceMetadata meta;
  SurfaceMesh s = read_surface(path, &meta);
  fmt::print("file: {}\n", path);
  fmt::print("surface: {} vertices, {} triangles\n", s.num_vertices(), s.num_faces());
  print_surface_metadata(path, meta, s.num_vertices());
  print_bbox(s.V, "file units");
  std::string problem = check_closed_oriented_manifold(s);
  const index_t comps = count_components(s);
  if (problem.empty()) {
    const real_t vol = enclosed_volume(s);
    fmt::print("closed oriented manifold: yes; components: {}{}\n", comps,
               vol < 0 ? " (oriented inward: the enclosed volume is negative; reverse the triangles)" : "");
    fmt::print("area: {:.10g}  enclosed volume: {:.10g}\n", surface_area(s), vol);
  } else {
    fmt::print("closed oriented manifold: NO ({}); components: {}\n", problem, comps);
    fmt::print("area: {:.10g}\n", surface_area(s));
  }
}

}  // namespace

void register_info(CLI::App& app) {
  auto opt = std::make_shared<InfoOptions>();
  auto* sub = app.add_subcommand("info",
                                 "Describe a mesh or surface file: counts, bounding box, volume, surface, "
                                 "quality, estimated spacing");
  sub->add_option("file", opt->path,
                  "tet mesh (.mesh Netgen/Medit, .msh, .vtu), surface (.off .stl .ply .gii, FreeSurfer lh.pial ...) "
                  "or FreeSurfer morph file (lh.curv, lh.thickness, ...)")
      ->required();
  sub->callback([opt] {
    if (!std::filesystem::exists(opt->path)) throw IoError(opt->path + ": no such file");
    if (is_volume_mesh(opt->path))
      info_volume(opt->path);
    else if (is_freesurfer_morph(opt->path))
      info_morph(opt->path);
    else
      info_surface(opt->path);
  });
}

}  // namespace cf::cli
