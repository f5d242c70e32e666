#pragma once
// Tet-mesh quality measures. (Header drafted by the lead for `cortexfold info`; the
// generation engineer owns and implements it in host/mesh/quality.cpp — extend freely,
// keep these names.)
#include <array>
#include <vector>

#include "host/mesh/tet_mesh.hpp"

namespace cf {

/// Quality of one tet.
struct TetQuality {
  real_t min_dihedral_deg = 0;  ///< smallest of the 6 interior dihedral angles, degrees (regular: 70.5288)
  real_t radius_ratio = 0;      ///< 3 r_in / R_circ in [0, 1] (regular: 1; slivers -> 0)
  real_t min_altitude = 0;      ///< smallest vertex-to-opposite-face distance (mesh units)
  real_t mean_edge = 0;         ///< mean of the 6 edge lengths (mesh units)
};

TetQuality tet_quality(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                       const Eigen::Vector3d& d);

/// Summary over a mesh (computed in parallel, deterministic).
struct MeshQuality {
  real_t min_dihedral_deg = 0, mean_dihedral_deg = 0;
  real_t min_radius_ratio = 0, mean_radius_ratio = 0;
  real_t min_altitude = 0, mean_edge = 0;
  index_t worst_tet = -1;                  ///< tet with the smallest radius ratio (0-based)
  index_t min_altitude_tet = -1;           ///< tet with the smallest altitude (0-based)
  std::array<size64_t, 10> radius_ratio_hist{};  ///< counts in [0,0.1), ..., [0.9,1.0]
  std::array<size64_t, 9> dihedral_hist{};       ///< min-dihedral counts in [0,10), ..., [80,90] deg
};

MeshQuality compute_mesh_quality(const TetMesh& mesh);

/// The reference codes' mesh spacing a: (mean + min surface edge length) / 2 over the edges of
/// the extracted surface (model.md §2). Mesh units.
real_t estimate_spacing(const TetMesh& mesh);

}  // namespace cf
