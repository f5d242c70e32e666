#pragma once
// Triangle surfaces: standalone (read from OFF/STL/PLY/GIFTI) or extracted from a tet mesh.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "host/mesh/tet_mesh.hpp"

namespace cf {

/// A triangle surface.
///   V  #V x 3  vertex positions
///   F  #F x 3  0-based vertex indices, counter-clockwise seen from outside (outward normal
///              (V[F1]-V[F0]) x (V[F2]-V[F0]))
struct SurfaceMesh {
  MatX3r V;
  MatX3i F;
  std::string source;

  index_t num_vertices() const { return static_cast<index_t>(V.rows()); }
  index_t num_faces() const { return static_cast<index_t>(F.rows()); }
};

/// The boundary of a tet mesh with its index maps (distinct types for the two index spaces).
///   surface          vertices are copies of the boundary nodes, triangles oriented outward
///   surf_to_node     #V  volume node of each surface vertex
///   node_to_surf     #N  surface vertex of each volume node (invalid for interior nodes)
///   face_tet         #F  the tet each boundary triangle belongs to
///   vertex_normals   #V x 3  area-weighted unit vertex normals (outward)
struct TetSurface {
  SurfaceMesh surface;
  std::vector<NodeId> surf_to_node;
  std::vector<SurfVertId> node_to_surf;
  std::vector<TetId> face_tet;
  MatX3r vertex_normals;
};

/// Extracts the faces that belong to exactly one tet, oriented outward (tets must be positive:
/// call validate_tet_mesh first). Throws DataError when the boundary is not a closed
/// 2-manifold (an edge in other than two boundary triangles), or when `mesh.file_triangles` is
/// non-empty and differs from the derived set (as unordered node triples).
TetSurface extract_surface(const TetMesh& mesh);

/// Area-weighted unit vertex normals of a surface (#V x 3). Isolated vertices get (0,0,0).
MatX3r area_weighted_vertex_normals(const SurfaceMesh& s);

/// Volume enclosed by a closed, outward-oriented surface (divergence theorem:
/// sum over faces of V0 . (V1 x V2) / 6).
real_t enclosed_volume(const SurfaceMesh& s);

/// Total area of a surface.
real_t surface_area(const SurfaceMesh& s);

/// Sum of tet volumes (positive tets).
real_t total_tet_volume(const TetMesh& mesh);

/// Checks for a closed oriented 2-manifold: every undirected edge in exactly two faces and
/// every directed edge in one. Returns an empty string when fine, else a message naming the
/// first offending edge/vertex (used by extract_surface and the analysis input checks).
std::string check_closed_oriented_manifold(const SurfaceMesh& s);

/// Number of connected components of the face graph (faces sharing an edge... by vertex).
index_t count_components(const SurfaceMesh& s);

}  // namespace cf
