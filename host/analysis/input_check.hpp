#pragma once
// Input checks of a surface before analysis. They refuse (DataError), never repair: a surface
// the pipeline cannot trust is reported with what is wrong, where, and what to change.
//
// Required: V finite; F indices in range with three distinct vertices per face; every
// undirected edge in exactly two faces and every directed edge in exactly one (closed oriented
// 2-manifold); one connected component; Euler characteristic V - E + F = 2 (a sphere); no
// unreferenced vertices; no repeated faces (same vertex set); outward orientation (enclosed
// signed volume sum_f V0.(V1 x V2)/6 > 0; faces counter-clockwise seen from outside).
// Counted but accepted: degenerate faces (area < 1e-12 x mean area), whose area the operator
// assembly clamps (operators.hpp) so simulation output with collapsed elements still runs.
#include <string>

#include "host/mesh/surface_mesh.hpp"

namespace cf::analysis {

struct SurfaceCheck {
  index_t num_vertices = 0;
  index_t num_faces = 0;
  index_t num_edges = 0;             ///< undirected
  index_t euler_characteristic = 0;  ///< V - E + F (counts referenced vertices only)
  index_t components = 0;            ///< connected components (vertices joined by faces)
  index_t nonfinite_vertices = 0;    ///< NaN/Inf coordinates
  index_t bad_index_faces = 0;       ///< index out of range or repeated within a face
  index_t boundary_edges = 0;        ///< undirected edges in one face
  index_t nonmanifold_edges = 0;     ///< undirected edges in more than two faces
  index_t misoriented_edges = 0;     ///< directed edges used twice (neighbouring faces disagree)
  index_t unreferenced_vertices = 0;
  index_t repeated_faces = 0;    ///< faces whose vertex set equals an earlier face's
  index_t degenerate_faces = 0;  ///< area < degenerate_rel * mean area (accepted, clamped)
  real_t signed_volume = 0;      ///< sum_f V0.(V1 x V2)/6 (> 0: outward)
  real_t area = 0;               ///< total area
  std::string first_problem;     ///< message naming the first offending element ("" = none)
  std::string kind;              ///< DataError kind of the first problem ("" = none)

  bool ok() const { return kind.empty(); }
};

struct SurfaceCheckOptions {
  real_t degenerate_rel = 1e-12;   ///< faces with area < degenerate_rel * mean area are counted
  bool refuse_degenerate = false;  ///< true: degenerate faces are an error, not a count
};

/// Runs every check and fills the record (does not throw for bad data; throws only if
/// F is empty-shaped wrongly, never). `s.source` names the surface in messages.
SurfaceCheck check_surface(const SurfaceMesh& s, const SurfaceCheckOptions& opt = {});

/// check_surface, then throws DataError(kind, "<source>: <problem>; <what to change>") unless
/// ok(). Returns the record.
SurfaceCheck require_valid_surface(const SurfaceMesh& s, const SurfaceCheckOptions& opt = {});

}  // namespace cf::analysis
