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
#include <Eigen/Core>

#include "host/analysis/operators.hpp"
#include "host/analysis/topology.hpp"
#include "host/mesh/surface_mesh.hpp"

namespace cf::analysis {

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
