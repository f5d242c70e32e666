#pragma once
// Per-vertex curvature textures (#V values each).
// Vertex normals: area-weighted face normals, normalised, pointing outward (faces
// counter-clockwise seen from outside).
//
// A1 "normal-edge angle" (the seed paper's "average angle between the vertex normal and the
//    edges to its neighbours"):
//      a_i = mean over 1-ring neighbours j of asin( n_i . (x_i - x_j) / |x_i - x_j| )  [radians]
//    0 on a plane, > 0 on convex parts (gyral crowns), < 0 in concave parts (sulcal fundi).
//    On a sphere of radius r with edge length h: a = asin(h / 2r), so a ~ h H depends on the
//    local edge length; a1_curvature_units gives 2 sin(a_i) / hbar_i (1/length, hbar_i = mean
//    length of the edges at i), which equals 1/r on a sphere.
// A2 cotangent mean curvature with Meyer's mixed area:
//      H_i = sign(h_i . n_i) |h_i| / (2 A_i^mix),  h_i = (K V)_i   [1/length]
//    H = +1/r on a sphere of radius r (positive on convex parts). Dividing by the barycentric
//    area instead would be 14.6 % off on spheres at every resolution.
//
// SD, SI, CV (sulcal depth, shape index, curvedness): host/analysis/descriptors.hpp.
//
// The texture choices (TextureKind and kTextures below) are the one list every reader of a
// texture name uses: `compare --texture`, `analyze --texture`, the study's [analysis] textures
// (docs/configuration.md lists the same names; tests/study/test_choices.cpp checks it).
#include <Eigen/Core>
#include <array>
#include <string>
#include <string_view>

#include "host/analysis/operators.hpp"
#include "host/analysis/topology.hpp"
#include "host/core/error.hpp"
#include "host/mesh/surface_mesh.hpp"

namespace cf::analysis {

enum class TextureKind {
  A1,           ///< normal-edge angle, radians
  A1Curvature,  ///< 2 sin(A1) / hbar, 1/length
  A2,           ///< cotangent mean curvature with mixed area, 1/length
  // Fold descriptors (host/analysis/descriptors.hpp):
  SulcalDepth,  ///< distance to the convex hull's boundary, length, >= 0
  ShapeIndex,   ///< Koenderink's shape index, dimensionless in [-1, 1]
  Curvedness,   ///< sqrt((k1^2 + k2^2) / 2), 1/length
};

struct TextureInfo {
  TextureKind kind;
  std::string_view name;  ///< as written on the command line, in configs and in file paths
  std::string_view unit;
  std::string_view description;
};
/// Every texture, in the order messages and help list them.
inline constexpr std::array<TextureInfo, 6> kTextures{{
    {TextureKind::A1, "A1", "radians", "normal-edge angle (the seed paper's)"},
    {TextureKind::A2, "A2", "1/length", "cotangent mean curvature with Meyer's mixed area"},
    {TextureKind::A1Curvature, "A1curv", "1/length", "2 sin(A1) / mean edge length"},
    {TextureKind::SulcalDepth, "SD", "length", "sulcal depth, distance to the convex hull"},
    {TextureKind::ShapeIndex, "SI", "1", "Koenderink shape index, +1 cap, -1 cup"},
    {TextureKind::Curvedness, "CV", "1/length", "Koenderink curvedness sqrt((k1^2+k2^2)/2)"},
}};
// The one default of every reader of a single texture (`compare --texture`, `analyze --texture`,
// CompareOptions::texture): A1, the seed paper's. A study's [analysis] textures default to A1
// and A2, the default first.
inline constexpr TextureKind kDefaultTexture = TextureKind::A1;
inline constexpr std::array<TextureKind, 2> kStudyDefaultTextures{kDefaultTexture, TextureKind::A2};

inline std::string to_string(TextureKind t) {
  for (const TextureInfo& i : kTextures)
    if (i.kind == t) return std::string(i.name);
  return "?";
}
/// "A1, A2, A1curv, SD, SI, CV"
inline std::string texture_names() {
  std::string s;
  for (const TextureInfo& i : kTextures) s += (s.empty() ? "" : ", ") + std::string(i.name);
  return s;
}
/// "A1 (normal-edge angle (...), radians), A2 (...)": option help.
inline std::string texture_help() {
  std::string s;
  for (const TextureInfo& i : kTextures)
    s += (s.empty() ? "" : ", ") + std::string(i.name) + " (" + std::string(i.description) + ", " +
         std::string(i.unit) + ")";
  return s;
}
/// The texture named `name`; UsageError "<where>: texture 'X' is not one of A1, A2, A1curv, ..."
/// otherwise (`where`: "--texture", or the config's "file:line: analysis.textures").
inline TextureKind parse_texture(std::string_view name, const std::string& where) {
  for (const TextureInfo& i : kTextures)
    if (i.name == name) return i.kind;
  throw UsageError(where + ": texture '" + std::string(name) + "' is not one of " + texture_names());
}

/// Area-weighted unit vertex normals (#V x 3); a vertex whose weighted sum vanishes gets (0,0,0).
MatX3r vertex_normals_area_weighted(const SurfaceMesh& s);

/// A1 in radians (#V). adj from vertex_adjacency(s.num_vertices(), s.F); N from
/// vertex_normals_area_weighted.
Eigen::VectorXd normal_edge_angle(const SurfaceMesh& s, const VertexAdjacency& adj, const MatX3r& N);

/// 2 sin(a_i) / hbar_i (#V, 1/length) from A1 values a (#V).
Eigen::VectorXd normal_edge_angle_curvature(const SurfaceMesh& s, const VertexAdjacency& adj, const Eigen::VectorXd& a);

/// A2 (#V, 1/length) from the assembled operators (K and area_mixed).
Eigen::VectorXd mean_curvature_cotangent(const SurfaceMesh& s, const SurfaceOperators& op, const MatX3r& N);

}  // namespace cf::analysis
