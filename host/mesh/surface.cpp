// Surface extraction from a tet mesh, and surface measures.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <limits>
#include <numeric>
#include <string>

#include "host/core/error.hpp"
#include "host/mesh/surface_mesh.hpp"

namespace cf {
namespace {

// A face as its sorted node triple plus the oriented triple and owning tet.
struct FaceRec {
  std::array<index_t, 3> key;  // sorted
  std::array<index_t, 3> tri;  // oriented outward from its tet
  index_t tet;
};

// Outward faces of a positive tet (x0,x1,x2,x3), det[x1-x0,x2-x0,x3-x0] > 0: the face opposite
// corner k, ordered so its right-hand normal points away from corner k.
constexpr int kTetFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

std::array<index_t, 3> sorted3(index_t a, index_t b, index_t c) {
  std::array<index_t, 3> k{a, b, c};
  std::sort(k.begin(), k.end());
  return k;
}

}  // namespace

TetSurface extract_surface(const TetMesh& mesh) {
  const index_t nt = mesh.num_tets();
  const index_t nn = mesh.num_nodes();
  std::vector<FaceRec> faces(static_cast<size_t>(nt) * 4);
  for (index_t e = 0; e < nt; ++e) {
    for (int f = 0; f < 4; ++f) {
      index_t a = mesh.tets(e, kTetFaces[f][0]), b = mesh.tets(e, kTetFaces[f][1]), c = mesh.tets(e, kTetFaces[f][2]);
      faces[static_cast<size_t>(e) * 4 + f] = FaceRec{sorted3(a, b, c), {a, b, c}, e};
    }
  }
  std::sort(faces.begin(), faces.end(),
            [](const FaceRec& x, const FaceRec& y) { return x.key != y.key ? x.key < y.key : x.tet < y.tet; });

  TetSurface out;
  std::vector<std::array<index_t, 3>> tris;  // volume-node indices
  for (size_t i = 0; i < faces.size();) {
    size_t j = i + 1;
    while (j < faces.size() && faces[j].key == faces[i].key) ++j;
    if (j - i == 1) {
      tris.push_back(faces[i].tri);
      out.face_tet.push_back(TetId(faces[i].tet));
    } else if (j - i > 2) {
      const auto& k = faces[i].key;
      throw_data_error("non-manifold", mesh.source, 0,
                       "face (" + std::to_string(k[0] + 1) + ", " + std::to_string(k[1] + 1) + ", " +
                           std::to_string(k[2] + 1) + ") belongs to " + std::to_string(j - i) +
                           " tetrahedra (elements " + std::to_string(faces[i].tet + 1) + " and " +
                           std::to_string(faces[i + 1].tet + 1) +
                           ", ...): a face can be shared by at most two; fix the mesh");
    }
    i = j;
  }
  if (tris.empty()) throw_data_error("empty", mesh.source, 0, "the mesh has no boundary faces");

  // Surface vertex numbering: boundary nodes in increasing volume-node order (deterministic).
  out.node_to_surf.assign(static_cast<size_t>(nn), SurfVertId());
  std::vector<char> on(static_cast<size_t>(nn), 0);
  for (const auto& t : tris)
    for (index_t v : t) on[static_cast<size_t>(v)] = 1;
  for (index_t v = 0; v < nn; ++v) {
    if (on[static_cast<size_t>(v)]) {
      out.node_to_surf[static_cast<size_t>(v)] = SurfVertId(static_cast<index_t>(out.surf_to_node.size()));
      out.surf_to_node.push_back(NodeId(v));
    }
  }
  SurfaceMesh& s = out.surface;
  s.source = mesh.source;
  s.V.resize(static_cast<Eigen::Index>(out.surf_to_node.size()), 3);
  for (size_t i = 0; i < out.surf_to_node.size(); ++i)
    s.V.row(static_cast<Eigen::Index>(i)) = mesh.nodes.row(out.surf_to_node[i].v);
  s.F.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (size_t f = 0; f < tris.size(); ++f)
    for (int k = 0; k < 3; ++k)
      s.F(static_cast<Eigen::Index>(f), k) = out.node_to_surf[static_cast<size_t>(tris[f][static_cast<size_t>(k)])].v;

  std::string problem = check_closed_oriented_manifold(s);
  if (!problem.empty()) {
    throw_data_error("non-manifold", mesh.source, 0,
                     "the boundary of the tet mesh is not a closed 2-manifold: " + problem +
                         " (node numbers are 1-based volume nodes of the file)");
  }

  // A triangle list in the file must be exactly the derived boundary (as node sets).
  if (mesh.file_triangles.rows() > 0) {
    std::vector<std::array<index_t, 3>> derived, listed;
    derived.reserve(tris.size());
    for (const auto& t : tris) derived.push_back(sorted3(t[0], t[1], t[2]));
    for (Eigen::Index f = 0; f < mesh.file_triangles.rows(); ++f)
      listed.push_back(sorted3(mesh.file_triangles(f, 0), mesh.file_triangles(f, 1), mesh.file_triangles(f, 2)));
    std::sort(derived.begin(), derived.end());
    std::vector<std::array<index_t, 3>> listed_sorted = listed;
    std::sort(listed_sorted.begin(), listed_sorted.end());
    if (listed_sorted != derived) {
      // Name the first listed triangle that is not a boundary face, or the count mismatch.
      std::string detail;
      for (size_t f = 0; f < listed.size() && detail.empty(); ++f) {
        if (!std::binary_search(derived.begin(), derived.end(), listed[f])) {
          detail = "listed triangle " + std::to_string(f + 1) + " (nodes " + std::to_string(listed[f][0] + 1) + ", " +
                   std::to_string(listed[f][1] + 1) + ", " + std::to_string(listed[f][2] + 1) +
                   ") is not a face of exactly one tetrahedron";
        }
      }
      for (size_t f = 0; f + 1 < listed_sorted.size() && detail.empty(); ++f) {
        if (listed_sorted[f] == listed_sorted[f + 1]) {
          detail = "triangle (nodes " + std::to_string(listed_sorted[f][0] + 1) + ", " +
                   std::to_string(listed_sorted[f][1] + 1) + ", " + std::to_string(listed_sorted[f][2] + 1) +
                   ") is listed twice";
        }
      }
      for (size_t f = 0; f < derived.size() && detail.empty(); ++f) {
        if (!std::binary_search(listed_sorted.begin(), listed_sorted.end(), derived[f])) {
          detail = "boundary face (nodes " + std::to_string(derived[f][0] + 1) + ", " +
                   std::to_string(derived[f][1] + 1) + ", " + std::to_string(derived[f][2] + 1) +
                   ") is missing from the file's triangle list";
        }
      }
      throw_data_error("surface-mismatch", mesh.source, 0,
                       detail + "; remove the triangle list or regenerate it from the tetrahedra");
    }
  }
  out.vertex_normals = area_weighted_vertex_normals(s);
  return out;
}

MatX3r area_weighted_vertex_normals(const SurfaceMesh& s) {
  MatX3r N = MatX3r::Zero(s.V.rows(), 3);
  for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
    Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
    Eigen::Vector3d n = (b - a).cross(c - a);  // |n| = 2 * area: area weighting
    for (int k = 0; k < 3; ++k) N.row(s.F(f, k)) += n.transpose();
  }
  for (Eigen::Index v = 0; v < N.rows(); ++v) {
    double len = N.row(v).norm();
    if (len > 0) N.row(v) /= len;
  }
  return N;
}

real_t enclosed_volume(const SurfaceMesh& s) {
  // Divergence theorem, summed relative to the vertex centroid to limit cancellation.
  Eigen::Vector3d c = s.V.colwise().mean();
  real_t vol = 0;
  for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
    Eigen::Vector3d a = s.V.row(s.F(f, 0)).transpose() - c, b = s.V.row(s.F(f, 1)).transpose() - c,
                    d = s.V.row(s.F(f, 2)).transpose() - c;
    vol += a.dot(b.cross(d));
  }
  return vol / 6.0;
}

real_t surface_area(const SurfaceMesh& s) {
  real_t area = 0;
  for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
    Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

real_t total_tet_volume(const TetMesh& mesh) {
  real_t vol = 0;
  for (index_t e = 0; e < mesh.num_tets(); ++e) {
    vol += signed_tet_volume(mesh.nodes.row(mesh.tets(e, 0)), mesh.nodes.row(mesh.tets(e, 1)),
                             mesh.nodes.row(mesh.tets(e, 2)), mesh.nodes.row(mesh.tets(e, 3)));
  }
  return vol;
}

std::string check_closed_oriented_manifold(const SurfaceMesh& s) {
  const index_t nv = s.num_vertices();
  const index_t nf = s.num_faces();
  // Directed edges (from, to, face), sorted by (from, to).
  struct DEdge {
    index_t a, b, f;
  };
  std::vector<DEdge> de;
  de.reserve(static_cast<size_t>(nf) * 3);
  for (index_t f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      index_t a = s.F(f, k), b = s.F(f, (k + 1) % 3);
      if (a < 0 || a >= nv || b < 0 || b >= nv)
        return "triangle " + std::to_string(f + 1) + " has a vertex index out of range";
      if (a == b) return "triangle " + std::to_string(f + 1) + " repeats vertex " + std::to_string(a + 1);
      de.push_back({a, b, f});
    }
  }
  auto less = [](const DEdge& x, const DEdge& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; };
  std::sort(de.begin(), de.end(), less);
  for (size_t i = 0; i + 1 < de.size(); ++i) {
    if (de[i].a == de[i + 1].a && de[i].b == de[i + 1].b) {
      return "edge (" + std::to_string(de[i].a + 1) + ", " + std::to_string(de[i].b + 1) +
             ") is traversed in the same direction by triangles " + std::to_string(de[i].f + 1) + " and " +
             std::to_string(de[i + 1].f + 1) + " (inconsistent orientation or an edge in more than two triangles)";
    }
  }
  // Every directed edge needs its twin.
  for (const DEdge& e : de) {
    DEdge twin{e.b, e.a, 0};
    if (!std::binary_search(de.begin(), de.end(), twin, less)) {
      return "edge (" + std::to_string(e.a + 1) + ", " + std::to_string(e.b + 1) + ") of triangle " +
             std::to_string(e.f + 1) + " has no opposite triangle (open boundary)";
    }
  }
  // Vertex manifoldness: the triangles around each vertex form one fan. For triangle (v,a,b)
  // (rotated so v is first) the fan steps a -> b; with the edge checks above each a has one
  // successor, so the fan is one cycle iff following successors from any start visits all.
  std::vector<index_t> first(static_cast<size_t>(nv) + 1, 0);
  for (index_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) ++first[static_cast<size_t>(s.F(f, k)) + 1];
  std::partial_sum(first.begin(), first.end(), first.begin());
  std::vector<std::pair<index_t, index_t>> fan(static_cast<size_t>(nf) * 3);
  std::vector<index_t> fill(first.begin(), first.end() - 1);
  for (index_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      index_t v = s.F(f, k);
      fan[static_cast<size_t>(fill[static_cast<size_t>(v)]++)] = {s.F(f, (k + 1) % 3), s.F(f, (k + 2) % 3)};
    }
  for (index_t v = 0; v < nv; ++v) {
    auto b = fan.begin() + first[static_cast<size_t>(v)], e = fan.begin() + first[static_cast<size_t>(v) + 1];
    const size_t n = static_cast<size_t>(e - b);
    if (n == 0) continue;  // unreferenced vertex: the analysis checks report it
    std::sort(b, e);
    index_t start = b->first, cur = start;
    size_t steps = 0;
    do {
      auto it = std::lower_bound(b, e, std::make_pair(cur, std::numeric_limits<index_t>::min()));
      if (it == e || it->first != cur) break;
      cur = it->second;
      ++steps;
    } while (cur != start && steps <= n);
    if (steps != n) {
      return "vertex " + std::to_string(v + 1) + " is non-manifold (its triangles form more than one fan)";
    }
  }
  return {};
}

index_t count_components(const SurfaceMesh& s) {
  // Union-find over vertices joined by triangle edges; counts components that hold triangles.
  const index_t nv = s.num_vertices();
  std::vector<index_t> parent(static_cast<size_t>(nv));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](index_t x) {
    while (parent[static_cast<size_t>(x)] != x) {
      parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
      x = parent[static_cast<size_t>(x)];
    }
    return x;
  };
  for (index_t f = 0; f < s.num_faces(); ++f) {
    index_t r0 = find(s.F(f, 0));
    for (int k = 1; k < 3; ++k) {
      index_t r = find(s.F(f, k));
      if (r != r0) parent[static_cast<size_t>(r)] = r0;
    }
  }
  std::vector<char> used(static_cast<size_t>(nv), 0);
  for (index_t f = 0; f < s.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) used[static_cast<size_t>(s.F(f, k))] = 1;
  index_t n = 0;
  for (index_t v = 0; v < nv; ++v)
    if (used[static_cast<size_t>(v)] && find(v) == v) ++n;
  return n;
}

}  // namespace cf
