#pragma once
// Tet-mesh quality measures (`cortexfold info`, `cortexfold mesh`), implemented in
// host/mesh/quality.cpp.
//
// Conventions. A tet is given by its corners (a, b, c, d) with signed volume
// V = det[b-a, c-a, d-a]/6 (positive after validate_tet_mesh). The measures use the signed V,
// so an inverted tet gets a negative radius ratio and a negative altitude (and is counted in
// MeshQuality::num_inverted); a degenerate tet (V = 0) gets 0 for both. Dihedral angles are
// the interior angles between the two faces meeting at each of the 6 edges.
#include <array>
#include <vector>

#include "host/mesh/surface_mesh.hpp"
#include "host/mesh/tet_mesh.hpp"

namespace cf {

/// Quality of one tet.
struct TetQuality {
  real_t min_dihedral_deg = 0;  ///< smallest of the 6 interior dihedral angles, degrees (regular: 70.5288)
  real_t radius_ratio = 0;      ///< 3 r_in / R_circ in [0, 1] (regular: 1; slivers -> 0)
  real_t min_altitude = 0;      ///< smallest vertex-to-opposite-face distance = 3V / max face area (mesh units)
  real_t mean_edge = 0;         ///< mean of the 6 edge lengths (mesh units)
};

/// Per-tet maths on four corner positions (no mesh). r_in = 3|V| / (sum of face areas);
/// R_circ = |l_ab^2 (ac x ad) + l_ac^2 (ad x ab) + l_ad^2 (ab x ac)| / (12 |V|) with edge vectors
/// from a (ab = b - a, ...); radius ratio = sign(V) 3 r_in / R_circ.
TetQuality tet_quality(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                       const Eigen::Vector3d& d);

/// Summary over a mesh (computed in parallel, deterministic).
/// "mean" is the plain average over tets (summed serially in tet order, so it is bitwise
/// independent of the thread count). Histograms count tets; a value outside the binned range is
/// clamped into the first or last bin (e.g. an inverted tet's negative radius ratio -> bin 0).
struct MeshQuality {
  real_t min_dihedral_deg = 0, mean_dihedral_deg = 0;
  real_t min_radius_ratio = 0, mean_radius_ratio = 0;
  real_t min_altitude = 0, mean_edge = 0;
  index_t worst_tet = -1;                        ///< tet with the smallest radius ratio (0-based)
  index_t min_altitude_tet = -1;                 ///< tet with the smallest altitude (0-based)
  std::array<size64_t, 10> radius_ratio_hist{};  ///< counts in [0,0.1), ..., [0.9,1.0]
  std::array<size64_t, 9> dihedral_hist{};       ///< min-dihedral counts in [0,10), ..., [80,90] deg
  // The rest of min/mean/max per measure.
  index_t num_tets = 0;
  index_t num_inverted = 0;         ///< tets with signed volume <= 0
  real_t max_min_dihedral_deg = 0;  ///< largest per-tet min dihedral (<= 70.5288)
  real_t max_radius_ratio = 0;
  real_t mean_altitude = 0, max_altitude = 0;
  real_t min_edge = 0, max_edge = 0;  ///< smallest / largest per-tet mean edge length
  index_t min_dihedral_tet = -1;      ///< tet with the smallest min dihedral (0-based)
};

/// Quality of every tet (#T entries, tet order), computed in parallel (OpenMP).
std::vector<TetQuality> tet_quality_for_tets(const TetMesh& mesh);

/// Summary of tet_quality_for_tets. Ties in the "worst" ids resolve to the smallest tet id.
/// An empty mesh gives the default-constructed summary (ids -1).
MeshQuality compute_mesh_quality(const TetMesh& mesh);

/// The reference codes' mesh spacing a: (mean + min surface edge length) / 2 over the edges of
/// the extracted surface (model.md §2). Mesh units.
/// Each undirected surface edge is counted once. (The reference loops over the triangles' three
/// edges; on a closed surface every edge is in exactly two triangles, so its mean is the same.)
/// Needs positive tets (extract_surface); throws what extract_surface throws.
real_t estimate_spacing(const TetMesh& mesh);

/// The same over a triangle surface's undirected edges (for a SurfaceMesh already in hand).
real_t estimate_spacing(const SurfaceMesh& surface);

/// Mean length of the undirected edges of a surface (mesh units; 0 for no faces).
real_t mean_edge_length(const SurfaceMesh& surface);

}  // namespace cf
