#pragma once
// Volume-mesh generation with the gmsh API. gmsh keeps global state: these functions
// initialise and finalise it per call and must not run concurrently in one process.
#include <string>

#include "host/mesh/surface_mesh.hpp"
#include "host/mesh/tet_mesh.hpp"

namespace cf {

/// Options of ellipsoid generation. Lengths in the mesh's own units.
struct EllipsoidSpec {
  double a = 1.0, b = 1.0, c = 1.0;  ///< semi-axes along x, y, z
  double h = 0.05;                   ///< target edge length (at the surface when graded)
  /// Graded mesh: edge length h within `fine_depth` of the surface, growing linearly to
  /// `h_core` at depth fine_depth + grade_width (gmsh Distance + Threshold fields).
  /// h_core <= h means uniform.
  double h_core = 0.0;
  double fine_depth = 0.0;
  double grade_width = 0.0;
  int algorithm3d = 10;  ///< gmsh Mesh.Algorithm3D: 10 = HXT (parallel, ~10x faster), 1 = Delaunay
  int optimize = 1;      ///< gmsh Mesh.Optimize
  int threads = 0;       ///< gmsh General.NumThreads (0 = OMP default)
  unsigned seed = 0;     ///< recorded; gmsh is deterministic for a given input and thread count
};

/// Generates an ellipsoid tet mesh (validated, positive tets, no file_triangles).
TetMesh generate_ellipsoid(const EllipsoidSpec& spec);

/// Tet mesh of the volume bounded by a closed triangle surface, target edge length h
/// (h <= 0: keep the surface triangles as they are and let gmsh size the interior).
TetMesh mesh_surface_interior(const SurfaceMesh& surface, double h, int algorithm3d = 10);

}  // namespace cf
