#include "host/analysis/input_check.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include "host/core/error.hpp"

namespace cf::analysis {

namespace {

struct UnionFind {
  std::vector<index_t> p;
  explicit UnionFind(index_t n) : p(static_cast<size_t>(n)) { std::iota(p.begin(), p.end(), 0); }
  index_t find(index_t x) {
    while (p[x] != x) x = p[x] = p[p[x]];
    return x;
  }
  void unite(index_t a, index_t b) {
    a = find(a);
    b = find(b);
    if (a != b) p[std::max(a, b)] = std::min(a, b);
  }
};

void note(SurfaceCheck& c, const char* kind, const std::string& msg) {
  if (c.kind.empty()) {
    c.kind = kind;
    c.first_problem = msg;
  }
}

}  // namespace

SurfaceCheck check_surface(const SurfaceMesh& s, const SurfaceCheckOptions& opt) {
  SurfaceCheck c;
  const index_t nv = s.num_vertices(), nf = s.num_faces();
  c.num_vertices = nv;
  c.num_faces = nf;
  if (nv == 0 || nf == 0) {
    note(c, "empty",
         "the surface has " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
             " triangles; a closed surface needs at least 4 of each");
    return c;
  }
  for (index_t v = 0; v < nv; ++v)
    if (!s.V.row(v).allFinite()) {
      if (c.nonfinite_vertices == 0)
        note(c, "nan-coordinate", "vertex " + std::to_string(v) + " has a NaN or infinite coordinate");
      ++c.nonfinite_vertices;
    }
  // Index range and distinct corners.
  std::vector<char> good(static_cast<size_t>(nf), 1);
  for (index_t f = 0; f < nf; ++f) {
    const index_t a = s.F(f, 0), b = s.F(f, 1), d = s.F(f, 2);
    const bool range = a >= 0 && b >= 0 && d >= 0 && a < nv && b < nv && d < nv;
    if (!range || a == b || b == d || a == d) {
      if (c.bad_index_faces == 0)
        note(c, range ? "degenerate-triangle" : "index-range",
             "triangle " + std::to_string(f) + " (" + std::to_string(a) + ", " + std::to_string(b) + ", " +
                 std::to_string(d) + ")" +
                 (range ? " repeats a vertex" : " has an index outside 0.." + std::to_string(nv - 1)));
      ++c.bad_index_faces;
      good[f] = 0;
    }
  }
  if (c.bad_index_faces > 0) return c;  // the remaining checks need valid indices

  // Repeated faces: same sorted vertex triple.
  {
    std::vector<std::pair<std::array<index_t, 3>, index_t>> keyed(static_cast<size_t>(nf));
    for (index_t f = 0; f < nf; ++f) {
      std::array<index_t, 3> k = {s.F(f, 0), s.F(f, 1), s.F(f, 2)};
      std::sort(k.begin(), k.end());
      keyed[f] = {k, f};
    }
    std::sort(keyed.begin(), keyed.end());
    for (size_t i = 1; i < keyed.size(); ++i)
      if (keyed[i].first == keyed[i - 1].first) {
        if (c.repeated_faces == 0)
          note(c, "repeated-triangle",
               "triangle " + std::to_string(keyed[i].second) + " repeats the vertices of triangle " +
                   std::to_string(keyed[i - 1].second));
        ++c.repeated_faces;
      }
  }

  // Edges: directed keys (a -> b); undirected counts from the (min,max) grouping.
  {
    std::vector<std::uint64_t> dir;
    dir.reserve(static_cast<size_t>(nf) * 3);
    for (index_t f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k)
        dir.push_back((static_cast<std::uint64_t>(static_cast<std::uint32_t>(s.F(f, k))) << 32) |
                      static_cast<std::uint32_t>(s.F(f, (k + 1) % 3)));
    std::vector<std::uint64_t> und(dir.size());
    for (size_t i = 0; i < dir.size(); ++i) {
      const std::uint32_t a = static_cast<std::uint32_t>(dir[i] >> 32),
                          b = static_cast<std::uint32_t>(dir[i] & 0xffffffffu);
      und[i] = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
    }
    std::sort(dir.begin(), dir.end());
    std::sort(und.begin(), und.end());
    auto edge_name = [](std::uint64_t k) {
      return "(" + std::to_string(k >> 32) + ", " + std::to_string(k & 0xffffffffu) + ")";
    };
    for (size_t i = 0; i < und.size();) {
      size_t j = i;
      while (j < und.size() && und[j] == und[i]) ++j;
      const size_t cnt = j - i;
      ++c.num_edges;
      if (cnt == 1) {
        if (c.boundary_edges == 0)
          note(c, "open-surface",
               "edge " + edge_name(und[i]) + " belongs to one triangle only (the surface has a hole)");
        ++c.boundary_edges;
      } else if (cnt > 2) {
        if (c.nonmanifold_edges == 0)
          note(c, "non-manifold",
               "edge " + edge_name(und[i]) + " belongs to " + std::to_string(cnt) + " triangles (must be exactly 2)");
        ++c.nonmanifold_edges;
      }
      i = j;
    }
    for (size_t i = 1; i < dir.size(); ++i)
      if (dir[i] == dir[i - 1]) {
        if (c.misoriented_edges == 0)
          note(c, "inconsistent-orientation",
               "directed edge " + edge_name(dir[i]) +
                   " is used by two triangles: neighbouring triangles are oriented oppositely");
        ++c.misoriented_edges;
      }
  }

  // Unreferenced vertices and components.
  std::vector<char> used(static_cast<size_t>(nv), 0);
  UnionFind uf(nv);
  for (index_t f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) used[s.F(f, k)] = 1;
    uf.unite(s.F(f, 0), s.F(f, 1));
    uf.unite(s.F(f, 0), s.F(f, 2));
  }
  index_t referenced = 0;
  for (index_t v = 0; v < nv; ++v) {
    if (!used[v]) {
      if (c.unreferenced_vertices == 0)
        note(c, "unreferenced-vertex",
             "vertex " + std::to_string(v) + " belongs to no triangle (remove unused vertices)");
      ++c.unreferenced_vertices;
    } else {
      ++referenced;
      if (uf.find(v) == v) ++c.components;
    }
  }
  if (c.components > 1)
    note(c, "components",
         "the surface has " + std::to_string(c.components) +
             " connected components; the analysis needs exactly one (one hemisphere "
             "or one brain surface per file)");
  c.euler_characteristic = referenced - c.num_edges + nf;
  if (c.euler_characteristic != 2)
    note(c, "topology",
         "Euler characteristic V - E + F = " + std::to_string(c.euler_characteristic) +
             " (a sphere-like surface has 2; handles or holes must be removed)");

  // Areas, degeneracy, orientation.
  std::vector<double> area(static_cast<size_t>(nf));
  double vol = 0, total = 0;
  for (index_t f = 0; f < nf; ++f) {
    const Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), d = s.V.row(s.F(f, 2));
    area[f] = 0.5 * (b - a).cross(d - a).norm();
    total += area[f];
    vol += a.dot(b.cross(d)) / 6.0;
  }
  c.area = total;
  c.signed_volume = vol;
  const double thresh = opt.degenerate_rel * total / nf;
  for (index_t f = 0; f < nf; ++f)
    if (!(area[f] >= thresh)) {
      if (c.degenerate_faces == 0 && opt.refuse_degenerate)
        note(c, "degenerate-triangle",
             fmt::format("triangle {} has area {:g} < {:g} x mean area {:g}", f, area[f], opt.degenerate_rel,
                         total / nf));
      ++c.degenerate_faces;
    }
  if (c.nonfinite_vertices == 0 && !(vol > 0))
    note(c, "inverted-surface",
         fmt::format("the enclosed signed volume is {:g}", vol) +
             " <= 0: triangles are ordered clockwise seen from outside (swap two indices of every "
             "triangle)");
  return c;
}

SurfaceCheck require_valid_surface(const SurfaceMesh& s, const SurfaceCheckOptions& opt) {
  SurfaceCheck c = check_surface(s, opt);
  if (!c.ok())
    throw DataError(c.kind, (s.source.empty() ? std::string("surface") : s.source) + ": " + c.first_problem +
                                " (the analysis refuses such surfaces rather "
                                "than repairing them)");
  return c;
}

}  // namespace cf::analysis
