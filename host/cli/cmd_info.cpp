// `cortexfold info FILE`: what a mesh or surface file holds, checked.
#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "host/cli/commands.hpp"
#include "host/core/error.hpp"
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

void info_surface(const std::string& path) {
  SurfaceMesh s = read_surface(path);
  fmt::print("file: {}\n", path);
  fmt::print("surface: {} vertices, {} triangles\n", s.num_vertices(), s.num_faces());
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
  sub->add_option("file", opt->path, "tet mesh (.mesh Netgen/Medit, .msh, .vtu) or surface (.off .stl .ply .gii)")
      ->required();
  sub->callback([opt] {
    if (!std::filesystem::exists(opt->path)) throw IoError(opt->path + ": no such file");
    if (is_volume_mesh(opt->path))
      info_volume(opt->path);
    else
      info_surface(opt->path);
  });
}

}  // namespace cf::cli
