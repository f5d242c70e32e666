#include "host/mesh/tet_mesh.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include "host/core/error.hpp"
#include "host/mesh/coordinate_range.hpp"
#include "host/mesh/mesh_source_info.hpp"

namespace cf {

void TetMesh::reset_input_ids() {
  node_input_id.resize(static_cast<std::size_t>(num_nodes()));
  std::iota(node_input_id.begin(), node_input_id.end(), index_t{0});
  tet_input_id.resize(static_cast<std::size_t>(num_tets()));
  std::iota(tet_input_id.begin(), tet_input_id.end(), index_t{0});
}

real_t signed_tet_volume(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                         const Eigen::Vector3d& d) {
  return (b - a).cross(c - a).dot(d - a) / 6.0;
}

namespace {

std::string fmt_g(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

// Names an entity for messages: "tet 17" (1-based position) or "tet 17 (file id 1234)".
struct Namer {
  const TetMesh& m;
  const MeshSourceInfo& info;
  long tet_line(index_t t) const {
    return static_cast<std::size_t>(t) < info.tet_line.size() ? info.tet_line[static_cast<std::size_t>(t)] : 0;
  }
  long node_line(index_t n) const {
    return static_cast<std::size_t>(n) < info.node_line.size() ? info.node_line[static_cast<std::size_t>(n)] : 0;
  }
  std::string tet(index_t t) const {
    std::string s = "tet " + std::to_string(static_cast<long long>(t) + 1) + " (1-based, file order";
    if (static_cast<std::size_t>(t) < info.tet_tag.size() && info.tet_tag[static_cast<std::size_t>(t)] != t + 1)
      s += "; element tag " + std::to_string(info.tet_tag[static_cast<std::size_t>(t)]);
    return s + ")";
  }
  std::string node(index_t n) const {
    std::string s = "node " + std::to_string(static_cast<long long>(n) + 1) + " (1-based";
    if (static_cast<std::size_t>(n) < info.node_tag.size() && info.node_tag[static_cast<std::size_t>(n)] != n + 1)
      s += "; node tag " + std::to_string(info.node_tag[static_cast<std::size_t>(n)]);
    return s + ")";
  }
  [[noreturn]] void tet_error(const std::string& kind, index_t t, const std::string& msg) const {
    throw_data_error(kind, m.source, tet_line(t), tet(t) + " " + msg);
  }
  [[noreturn]] void node_error(const std::string& kind, index_t n, const std::string& msg) const {
    throw_data_error(kind, m.source, node_line(n), node(n) + " " + msg);
  }
};

}  // namespace

ValidateReport validate_tet_mesh(TetMesh& mesh, const ValidateOptions& opt, const MeshSourceInfo& info) {
  const Namer nm{mesh, info};
  const index_t nn = mesh.num_nodes();
  const index_t nt = mesh.num_tets();
  if (nn == 0 || nt == 0) {
    throw_data_error("empty", mesh.source, 0,
                     "the mesh has " + std::to_string(nn) + " nodes and " + std::to_string(nt) +
                         " tets; a tet mesh needs at least one tet");
  }
  if (mesh.tet_domain.size() != static_cast<std::size_t>(nt)) mesh.tet_domain.assign(static_cast<std::size_t>(nt), 1);
  if (mesh.node_input_id.size() != static_cast<std::size_t>(nn) ||
      mesh.tet_input_id.size() != static_cast<std::size_t>(nt)) {
    mesh.reset_input_ids();
  }

  // Coordinates.
  for (index_t i = 0; i < nn; ++i) {
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(mesh.nodes(i, k))) {
        nm.node_error("nan-coordinate", i,
                      "has a non-finite coordinate (" + fmt_g(mesh.nodes(i, k)) + "); every coordinate must be finite");
      }
    }
  }
  // Magnitudes and extent (before any volume: 1e308 would overflow them, 1e-300 underflow).
  if (const auto issue = find_coordinate_range_issue(mesh.nodes)) {
    nm.node_error("coordinate-range", issue->row, describe_coordinate_range_issue(*issue, nm.node(issue->row2)));
  }
  // Index range and repeated nodes.
  for (index_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 4; ++k) {
      const index_t v = mesh.tets(t, k);
      if (v < 0 || v >= nn) {
        nm.tet_error("index-range", t,
                     "refers to node " + std::to_string(static_cast<long long>(v) + 1) +
                         " but node ids run from 1 to " + std::to_string(nn) + "; fix the connectivity");
      }
    }
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b)
        if (mesh.tets(t, a) == mesh.tets(t, b)) {
          nm.tet_error("repeated-node", t,
                       "uses node " + std::to_string(static_cast<long long>(mesh.tets(t, a)) + 1) +
                           " twice; a tet needs four distinct nodes (remove or re-mesh this element)");
        }
  }
  // Volumes: one pass for the mean, one to check and orient.
  std::vector<real_t> vol(static_cast<std::size_t>(nt));
  real_t sum_abs = 0.0;
  for (index_t t = 0; t < nt; ++t) {
    const Eigen::Vector3d a = mesh.nodes.row(mesh.tets(t, 0)).transpose();
    const Eigen::Vector3d b = mesh.nodes.row(mesh.tets(t, 1)).transpose();
    const Eigen::Vector3d c = mesh.nodes.row(mesh.tets(t, 2)).transpose();
    const Eigen::Vector3d d = mesh.nodes.row(mesh.tets(t, 3)).transpose();
    vol[static_cast<std::size_t>(t)] = signed_tet_volume(a, b, c, d);
    sum_abs += std::abs(vol[static_cast<std::size_t>(t)]);
  }
  const real_t mean_abs = sum_abs / nt;
  ValidateReport rep;
  for (index_t t = 0; t < nt; ++t) {
    const real_t v = vol[static_cast<std::size_t>(t)];
    if (!(std::abs(v) > opt.rel_min_volume * mean_abs) || mean_abs == 0.0) {
      nm.tet_error("degenerate-tet", t,
                   "has volume " + fmt_g(v) + " = " + fmt_g(mean_abs > 0 ? std::abs(v) / mean_abs : 0.0) +
                       " x the mean |volume| " + fmt_g(mean_abs) + ", at or below rel_min_volume " +
                       fmt_g(opt.rel_min_volume) + " (flat or collapsed element); re-mesh or remove it");
    }
    if (v < 0) {
      if (!opt.fix_orientation) {
        nm.tet_error(
            "inverted-tet", t,
            "has negative signed volume " + fmt_g(v) + "; swap two of its node ids or enable orientation fixing");
      }
      std::swap(mesh.tets(t, 2), mesh.tets(t, 3));
      ++rep.reoriented;
    }
  }
  // Duplicate tets: sort the sorted node quadruples (O(T log T)).
  {
    std::vector<std::pair<std::array<index_t, 4>, index_t>> keys(static_cast<std::size_t>(nt));
    for (index_t t = 0; t < nt; ++t) {
      std::array<index_t, 4> k{mesh.tets(t, 0), mesh.tets(t, 1), mesh.tets(t, 2), mesh.tets(t, 3)};
      std::sort(k.begin(), k.end());
      keys[static_cast<std::size_t>(t)] = {k, t};
    }
    std::sort(keys.begin(), keys.end());
    for (std::size_t i = 1; i < keys.size(); ++i) {
      if (keys[i].first == keys[i - 1].first) {
        const index_t first = keys[i - 1].second, dup = keys[i].second;
        nm.tet_error("duplicate-tet", dup,
                     "has the same four nodes as " + nm.tet(first) + "; remove the duplicate element");
      }
    }
  }
  // Unused nodes.
  if (opt.reject_unused_nodes) {
    std::vector<char> used(static_cast<std::size_t>(nn), 0);
    for (index_t t = 0; t < nt; ++t)
      for (int k = 0; k < 4; ++k) used[static_cast<std::size_t>(mesh.tets(t, k))] = 1;
    for (index_t i = 0; i < nn; ++i) {
      if (!used[static_cast<std::size_t>(i)]) {
        const auto n_unused = std::count(used.begin(), used.end(), char{0});
        nm.node_error("unused-node", i,
                      "belongs to no tet (" + std::to_string(n_unused) +
                          " unused nodes in all); remove unused nodes or set reject_unused_nodes=false");
      }
    }
  }
  return rep;
}

ValidateReport validate_tet_mesh(TetMesh& mesh, const ValidateOptions& opt) {
  return validate_tet_mesh(mesh, opt, MeshSourceInfo{});
}

}  // namespace cf
