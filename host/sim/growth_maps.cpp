#include "host/sim/growth_maps.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <sstream>

#include "host/core/error.hpp"
#include "host/core/input_file.hpp"
#include "host/io/freesurfer.hpp"
#include "host/io/surface_formats.hpp"
#include "host/mesh/row_kdtree.hpp"

namespace cf {

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

const char* kOrderHint =
    "a growth map has one value per boundary vertex of the mesh, in the order growth.map_vertex_order names "
    "(\"input\": boundary nodes in mesh-file order, the input surface of `cortexfold mesh from-surface` without "
    "--size; \"result\": the surface `cortexfold export` writes); see docs/configuration.md [growth]";

}  // namespace

const char* map_vertex_order_name(MapVertexOrder o) { return o == MapVertexOrder::Result ? "result" : "input"; }

bool parse_map_vertex_order(const std::string& s, MapVertexOrder* out) {
  if (s == "input")
    *out = MapVertexOrder::Input;
  else if (s == "result")
    *out = MapVertexOrder::Result;
  else
    return false;
  return true;
}

std::vector<double> read_vertex_values(const std::string& path) {
  check_input_file(path, "growth map");
  if (!std::filesystem::exists(path)) throw IoError("growth map " + path + " does not exist");
  const std::string l = lower(path);
  if (ends_with(l, ".annot"))
    throw DataError("unsupported",
                    path +
                        ": FreeSurfer .annot files are not read; convert the annotation to a GIFTI label file "
                        "(mris_convert --annot lh.aparc.annot lh.white lh.aparc.label.gii) and give its labels "
                        "in the *_labels table");
  if (ends_with(l, ".gii")) {
    std::vector<GiftiTextureInfo> info;
    std::vector<SurfaceTexture> arrays = read_gifti_textures(path, &info);
    if (arrays.size() != 1) {
      std::string names;
      for (size_t k = 0; k < arrays.size(); ++k)
        names += (k ? ", " : "") + (arrays[k].name.empty() ? std::string("(unnamed)") : arrays[k].name);
      throw DataError("bad-format",
                      arrays.empty()
                          ? path +
                                ": no per-vertex data array (Dimensionality 1); is this a .surf.gii surface? A "
                                "growth map is a .func.gii/.shape.gii/.label.gii with one array"
                          : fmt::format("{}: {} per-vertex data arrays ({}); a growth map reads exactly one: save the "
                                        "one you want alone (e.g. nibabel, wb_command -metric-merge -column)",
                                        path, arrays.size(), names));
    }
    return std::move(arrays[0].values);
  }
  switch (freesurfer_file_kind(path)) {
    case FreeSurferFileKind::Morph:
    case FreeSurferFileKind::OldMorph:
      return read_freesurfer_morph(path).values;
    default:
      break;
  }
  throw DataError("unsupported", path +
                                     ": not a growth map file; accepted: GIFTI .func.gii/.shape.gii/.label.gii with "
                                     "one array, or a FreeSurfer morph file (lh.thickness, lh.curv, ...)");
}

std::vector<long long> read_freesurfer_label_vertices(const std::string& path) {
  const std::string text = read_input_file(path, "no_growth_mask label file");
  std::istringstream in(text);
  std::string line;
  long lineno = 0;
  long long declared = -1;
  std::vector<long long> out;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (lineno == 1 && !line.empty() && line[0] == '#') continue;  // "#!ascii label, from subject ..."
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::istringstream ls(line);
    if (declared < 0) {
      std::string rest;
      if (!(ls >> declared) || declared < 0 || (ls >> rest))
        throw_data_error("bad-format", path, lineno, "expected the vertex count of a FreeSurfer ASCII label");
      continue;
    }
    long long v = 0;
    double x = 0, y = 0, z = 0, val = 0;
    std::string rest;
    if (!(ls >> v >> x >> y >> z >> val) || (ls >> rest))
      throw_data_error("bad-format", path, lineno, "expected 'vertex x y z value' (FreeSurfer ASCII label)");
    if (v < 0) throw_data_error("index-range", path, lineno, "negative vertex number " + std::to_string(v));
    out.push_back(v);
  }
  if (declared < 0) throw_data_error("bad-format", path, 0, "empty file; expected a FreeSurfer ASCII label");
  if (static_cast<long long>(out.size()) != declared)
    throw_data_error("count-mismatch", path, 0,
                     fmt::format("the header declares {} vertices, the file lists {}", declared, out.size()));
  return out;
}

std::vector<index_t> map_index_of_surface_vertices(const TetMesh& mesh, const TetSurface& surf, MapVertexOrder order) {
  const size_t S = surf.surf_to_node.size();
  std::vector<index_t> idx(S);
  std::iota(idx.begin(), idx.end(), 0);
  if (order == MapVertexOrder::Result) return idx;
  auto input_id = [&](index_t s) {
    const index_t n = surf.surf_to_node[static_cast<size_t>(s)].v;
    return static_cast<size_t>(n) < mesh.node_input_id.size() ? mesh.node_input_id[static_cast<size_t>(n)] : n;
  };
  std::vector<index_t> by_input = idx;  // surface vertices sorted by the input id of their node
  std::sort(by_input.begin(), by_input.end(), [&](index_t a, index_t b) { return input_id(a) < input_id(b); });
  for (size_t k = 0; k < S; ++k) idx[static_cast<size_t>(by_input[k])] = static_cast<index_t>(k);
  return idx;
}

std::vector<double> load_surface_map(const GrowthMapSource& src, const std::string& key,
                                     const std::vector<index_t>& map_index, const std::string& mesh_name,
                                     bool zero_allowed) {
  const std::vector<double> file_values = read_vertex_values(src.path);
  const size_t S = map_index.size();
  if (file_values.size() != S)
    throw DataError("count-mismatch",
                    fmt::format("{} ({}): {} values, but the mesh {} has {} boundary (surface) vertices; {}", src.path,
                                key, file_values.size(), mesh_name, S, kOrderHint));
  std::vector<double> mv(file_values.size());
  for (size_t k = 0; k < file_values.size(); ++k) {
    const double v = file_values[k];
    double m = v;
    if (!src.labels.empty()) {
      // integer labels only (|v| < 2^53: exact in a double, and far beyond any label table)
      const bool integral = std::isfinite(v) && std::abs(v) < 9.0e15 && std::floor(v) == v;
      const long long lab = integral ? static_cast<long long>(v) : 0;
      if (!integral)
        throw DataError("bad-value", fmt::format("{} ({}): vertex {} (0-based) has value {}, not an integer label; "
                                                 "{}_labels needs a label file (e.g. .label.gii)",
                                                 src.path, key, k, v, key));
      const auto it = src.labels.find(lab);
      if (it == src.labels.end())
        throw DataError("bad-value", fmt::format("{} ({}): vertex {} (0-based) has label {}, which {}_labels does not "
                                                 "list; add {} = <multiplier> to {}_labels",
                                                 src.path, key, k, lab, key, lab, key));
      m = it->second;
    }
    if (!std::isfinite(m) || m < 0 || (!zero_allowed && m == 0))
      throw DataError(
          "bad-value",
          fmt::format("{} ({}): vertex {} (0-based) has multiplier {}; {} multipliers must be finite and {}", src.path,
                      key, k, m, key, zero_allowed ? ">= 0" : "> 0"));
    mv[k] = m;
  }
  std::vector<double> out(S);
  for (size_t s = 0; s < S; ++s) out[s] = mv[static_cast<size_t>(map_index[s])];
  return out;
}

std::vector<double> smooth_surface_values(const MatX3r& V, const std::vector<double>& values, double radius) {
  if (!(radius > 0)) return values;
  const index_t S = static_cast<index_t>(V.rows());
  RowCloud cloud{&V};
  RowKdTree<index_t> tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  const double sigma = 0.5 * radius, c = 1.0 / (2.0 * sigma * sigma);
  std::vector<double> out(static_cast<size_t>(S));
#pragma omp parallel
  {
    std::vector<std::pair<index_t, real_t>> found;
#pragma omp for schedule(static)
    for (index_t v = 0; v < S; ++v) {
      found.clear();
      const Eigen::RowVector3d p = V.row(v);
      tree.radiusSearch(p.data(), radius * radius, found, nanoflann::SearchParams(32, 0, false));
      // fixed summation order (vertex index): the result does not depend on the tree or threads
      std::sort(found.begin(), found.end());
      double num = 0, den = 0;
      for (const auto& [u, d2] : found) {
        const double w = std::exp(-c * d2);
        num += w * values[static_cast<size_t>(u)];
        den += w;
      }
      out[static_cast<size_t>(v)] = num / den;  // den >= 1: v itself is at distance 0
    }
  }
  return out;
}

NodeGrowthMaps build_node_growth_maps(const GrowthMapsConfig& cfg, const TetMesh& mesh, const TetSurface& surf,
                                      const std::vector<SurfVertId>& csn) {
  NodeGrowthMaps out;
  if (!cfg.any()) return out;
  const MatX3r& V = surf.surface.V;
  const size_t S = static_cast<size_t>(V.rows()), N = csn.size();
  const std::vector<index_t> map_index = map_index_of_surface_vertices(mesh, surf, cfg.order);
  const std::string mesh_name = mesh.source.empty() ? std::string("(unnamed)") : mesh.source;
  auto to_nodes = [&](const std::vector<double>& sv) {
    std::vector<real_t> nv(N);
    for (size_t i = 0; i < N; ++i) nv[i] = sv[static_cast<size_t>(csn[i].v)];
    return nv;
  };
  auto range = [](const std::vector<double>& v, double* lo, double* hi) {
    *lo = *std::min_element(v.begin(), v.end());
    *hi = *std::max_element(v.begin(), v.end());
  };
  if (cfg.H.set()) {
    const std::vector<double> h = smooth_surface_values(
        V, load_surface_map(cfg.H, "growth.H_map", map_index, mesh_name, false), cfg.smoothing_radius);
    range(h, &out.H_min, &out.H_max);
    out.H_scale = to_nodes(h);
  }
  if (cfg.alpha.set() || !cfg.mask.empty()) {
    std::vector<double> a(S, 1.0);
    if (cfg.alpha.set())
      a = smooth_surface_values(V, load_surface_map(cfg.alpha, "growth.alpha_map", map_index, mesh_name, true),
                                cfg.smoothing_radius);
    if (!cfg.mask.empty()) {
      std::vector<char> masked_file(S, 0);  // in map order
      if (ends_with(lower(cfg.mask), ".label")) {
        for (long long v : read_freesurfer_label_vertices(cfg.mask)) {
          if (v >= static_cast<long long>(S))
            throw DataError("index-range",
                            fmt::format("{} (growth.no_growth_mask): vertex {} is outside the mesh {}'s {} boundary "
                                        "vertices (0..{}); {}",
                                        cfg.mask, v, mesh_name, S, S - 1, kOrderHint));
          masked_file[static_cast<size_t>(v)] = 1;
        }
      } else {
        const std::vector<double> mv = read_vertex_values(cfg.mask);
        if (mv.size() != S)
          throw DataError("count-mismatch",
                          fmt::format("{} (growth.no_growth_mask): {} values, but the mesh {} has {} boundary "
                                      "(surface) vertices; {}",
                                      cfg.mask, mv.size(), mesh_name, S, kOrderHint));
        for (size_t k = 0; k < S; ++k) {
          if (!std::isfinite(mv[k]))
            throw DataError("bad-value",
                            fmt::format("{} (growth.no_growth_mask): vertex {} (0-based) is {}", cfg.mask, k, mv[k]));
          if (cfg.mask_labels.empty())
            masked_file[k] = mv[k] >= cfg.mask_threshold;
          else
            masked_file[k] = std::any_of(cfg.mask_labels.begin(), cfg.mask_labels.end(),
                                         [&](long long l) { return static_cast<double>(l) == mv[k]; });
        }
      }
      for (size_t s = 0; s < S; ++s)
        if (masked_file[static_cast<size_t>(map_index[s])]) {
          a[s] = 0.0;
          ++out.masked_vertices;
        }
    }
    range(a, &out.alpha_min, &out.alpha_max);
    out.alpha_scale = to_nodes(a);
  }
  return out;
}

}  // namespace cf
