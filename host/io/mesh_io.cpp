// Format dispatch for tet meshes, and the Netgen / Medit / Gmsh 2.2 writers (VTU: vtu.hpp).
#include "host/io/mesh_io.hpp"

#include <spdlog/spdlog.h>

#include <fstream>
#include <string>

#include "host/core/atomic_file.hpp"
#include "host/core/input_file.hpp"
#include "host/io/io_detail.hpp"
#include "host/io/vtu.hpp"
#include "host/mesh/mesh_source_info.hpp"
#include "host/mesh/surface_mesh.hpp"

namespace cf {

using io_detail::ends_with_ci;

MeshFormat detect_mesh_format(const std::string& path) {
  if (ends_with_ci(path, ".msh")) return MeshFormat::Gmsh;
  if (ends_with_ci(path, ".vtu")) return MeshFormat::Vtu;
  if (ends_with_ci(path, ".mesh")) {
    // Medit files start with the keyword MeshVersionFormatted (after optional '#' comments);
    // Netgen neutral files start with the node count.
    // The first 4 KiB decide (the keyword comes first, after comments).
    const std::string head = read_input_file(path, "mesh file", 4096);
    io_detail::TokenReader tr(io_detail::strip_bom(head), path, '#');
    std::string_view tok;
    if (tr.next(tok) && io_detail::to_lower(tok) == "meshversionformatted") return MeshFormat::Medit;
    return MeshFormat::Netgen;
  }
  if (ends_with_ci(path, ".vtk")) {
    throw_data_error("unsupported", path, 0,
                     "legacy .vtk files are not supported; convert to XML .vtu (e.g. meshio convert in.vtk out.vtu)");
  }
  throw_data_error("unsupported", path, 0,
                   "unknown tet-mesh extension; use .mesh (Netgen neutral or Medit), .msh (gmsh ASCII 2.2/4.1) "
                   "or .vtu");
}

namespace io_detail {

TetMesh read_tet_mesh_with_info(const std::string& path, MeshFormat fmt, MeshSourceInfo& info) {
  check_input_file(path, "mesh file");  // before the extension: "/dev/zero is a character device"
  if (fmt == MeshFormat::Auto) fmt = detect_mesh_format(path);
  const std::string file = read_whole_file(path);
  // VTU is XML (parse_xml strips a byte-order mark); the others are line-based text.
  const std::string_view data = fmt == MeshFormat::Vtu ? std::string_view(file) : line_text(file, path);
  switch (fmt) {
    case MeshFormat::Netgen:
      return parse_netgen(data, path, info);
    case MeshFormat::Medit:
      return parse_medit(data, path, info);
    case MeshFormat::Gmsh:
      return parse_gmsh(data, path, info);
    case MeshFormat::Vtu:
      return parse_vtu(data, path, info);
    case MeshFormat::Auto:
      break;
  }
  throw_data_error("unsupported", path, 0, "no reader for this format");
}

}  // namespace io_detail

TetMesh read_tet_mesh(const std::string& path, MeshFormat fmt) {
  MeshSourceInfo info;
  return io_detail::read_tet_mesh_with_info(path, fmt, info);
}

TetMesh load_tet_mesh(const std::string& path, const ValidateOptions& opt) { return load_tet_mesh(path, opt, nullptr); }

TetMesh load_tet_mesh(const std::string& path, const ValidateOptions& opt, ValidateReport* report) {
  MeshSourceInfo info;
  TetMesh m = io_detail::read_tet_mesh_with_info(path, MeshFormat::Auto, info);
  const ValidateReport rep = validate_tet_mesh(m, opt, info);
  if (rep.reoriented > 0) {
    spdlog::info("{}: reoriented {} of {} tets (negative signed volume in file order; last two node ids swapped)", path,
                 rep.reoriented, m.num_tets());
  }
  if (report) *report = rep;
  return m;
}

namespace {

void append_int(std::string& out, long long v) { out += std::to_string(v); }

std::string netgen_text(const TetMesh& mesh, const TetSurface& surf) {
  std::string out;
  out.reserve(static_cast<std::size_t>(mesh.num_nodes()) * 60 + static_cast<std::size_t>(mesh.num_tets()) * 40);
  append_int(out, mesh.num_nodes());
  out += '\n';
  for (index_t i = 0; i < mesh.num_nodes(); ++i) {
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      io_detail::append_g17(out, mesh.nodes(i, k));
    }
    out += '\n';
  }
  append_int(out, mesh.num_tets());
  out += '\n';
  for (index_t e = 0; e < mesh.num_tets(); ++e) {
    append_int(out,
               static_cast<std::size_t>(e) < mesh.tet_domain.size() ? mesh.tet_domain[static_cast<std::size_t>(e)] : 1);
    for (int k = 0; k < 4; ++k) {
      out += ' ';
      append_int(out, static_cast<long long>(mesh.tets(e, k)) + 1);
    }
    out += '\n';
  }
  const SurfaceMesh& s = surf.surface;
  append_int(out, s.num_faces());
  out += '\n';
  for (index_t f = 0; f < s.num_faces(); ++f) {
    const index_t t = surf.face_tet[static_cast<std::size_t>(f)].v;
    append_int(out,
               static_cast<std::size_t>(t) < mesh.tet_domain.size() ? mesh.tet_domain[static_cast<std::size_t>(t)] : 1);
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_int(out, static_cast<long long>(surf.surf_to_node[static_cast<std::size_t>(s.F(f, k))].v) + 1);
    }
    out += '\n';
  }
  return out;
}

std::string medit_text(const TetMesh& mesh, const TetSurface& surf) {
  std::string out = "MeshVersionFormatted 2\n\nDimension 3\n\nVertices\n";
  append_int(out, mesh.num_nodes());
  out += '\n';
  for (index_t i = 0; i < mesh.num_nodes(); ++i) {
    for (int k = 0; k < 3; ++k) {
      io_detail::append_g17(out, mesh.nodes(i, k));
      out += ' ';
    }
    out += "0\n";
  }
  out += "\nTetrahedra\n";
  append_int(out, mesh.num_tets());
  out += '\n';
  for (index_t e = 0; e < mesh.num_tets(); ++e) {
    for (int k = 0; k < 4; ++k) {
      append_int(out, static_cast<long long>(mesh.tets(e, k)) + 1);
      out += ' ';
    }
    append_int(out,
               static_cast<std::size_t>(e) < mesh.tet_domain.size() ? mesh.tet_domain[static_cast<std::size_t>(e)] : 1);
    out += '\n';
  }
  const SurfaceMesh& s = surf.surface;
  out += "\nTriangles\n";
  append_int(out, s.num_faces());
  out += '\n';
  for (index_t f = 0; f < s.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      append_int(out, static_cast<long long>(surf.surf_to_node[static_cast<std::size_t>(s.F(f, k))].v) + 1);
      out += ' ';
    }
    out += "1\n";
  }
  out += "\nEnd\n";
  return out;
}

// Gmsh ASCII 2.2: nodes tagged 1..N, tets as type 4 with tags (physical = elementary = domain),
// boundary triangles as type 2 with physical tag 1 after the tets.
std::string gmsh22_text(const TetMesh& mesh, const TetSurface& surf) {
  std::string out = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n";
  append_int(out, mesh.num_nodes());
  out += '\n';
  for (index_t i = 0; i < mesh.num_nodes(); ++i) {
    append_int(out, static_cast<long long>(i) + 1);
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      io_detail::append_g17(out, mesh.nodes(i, k));
    }
    out += '\n';
  }
  out += "$EndNodes\n$Elements\n";
  const SurfaceMesh& s = surf.surface;
  append_int(out, static_cast<long long>(mesh.num_tets()) + s.num_faces());
  out += '\n';
  long long tag = 1;
  for (index_t e = 0; e < mesh.num_tets(); ++e, ++tag) {
    const int d =
        static_cast<std::size_t>(e) < mesh.tet_domain.size() ? mesh.tet_domain[static_cast<std::size_t>(e)] : 1;
    append_int(out, tag);
    out += " 4 2 ";
    append_int(out, d);
    out += ' ';
    append_int(out, d);
    for (int k = 0; k < 4; ++k) {
      out += ' ';
      append_int(out, static_cast<long long>(mesh.tets(e, k)) + 1);
    }
    out += '\n';
  }
  for (index_t f = 0; f < s.num_faces(); ++f, ++tag) {
    append_int(out, tag);
    out += " 2 2 1 1";
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_int(out, static_cast<long long>(surf.surf_to_node[static_cast<std::size_t>(s.F(f, k))].v) + 1);
    }
    out += '\n';
  }
  out += "$EndElements\n";
  return out;
}

}  // namespace

void write_tet_mesh(const TetMesh& mesh, const std::string& path, MeshFormat fmt,
                    const std::vector<MeshField>& point_data, const std::vector<MeshField>& cell_data) {
  if (fmt == MeshFormat::Auto) {
    if (ends_with_ci(path, ".mesh"))
      fmt = MeshFormat::Netgen;
    else if (ends_with_ci(path, ".vtu"))
      fmt = MeshFormat::Vtu;
    else if (ends_with_ci(path, ".msh"))
      fmt = MeshFormat::Gmsh;
    else
      throw UsageError(path + ": unknown tet-mesh output extension; use .mesh (Netgen neutral), .msh or .vtu");
  }
  if (fmt == MeshFormat::Vtu) {
    write_vtu(mesh, path, VtuEncoding::Base64, point_data, cell_data);
    return;
  }
  if (!point_data.empty() || !cell_data.empty()) {
    throw UsageError(path + ": point/cell data can only be written to .vtu; choose a .vtu output");
  }
  const TetSurface surf = extract_surface(mesh);
  const std::string text = fmt == MeshFormat::Netgen  ? netgen_text(mesh, surf)
                           : fmt == MeshFormat::Medit ? medit_text(mesh, surf)
                                                      : gmsh22_text(mesh, surf);
  write_file_atomically(path,
                        [&](std::ostream& os) { os.write(text.data(), static_cast<std::streamsize>(text.size())); });
}

}  // namespace cf
