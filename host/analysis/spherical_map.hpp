#pragma once
// The spectral spherical map and its quality record.
//   S_i = (s_x u_{k_x,i}, s_y u_{k_y,i}, s_z u_{k_z,i}) / ||.||   (#V x 3, unit vectors)
// with (k_d, s_d) from select_eigenfunctions. Quality, over the surface's faces F (#F x 3):
//   flipped triangle: det(S_a, S_b, S_c) < 0 (faces are counter-clockwise seen from outside,
//                     so an orientation-preserving map keeps det > 0);
//   flipped_area_fraction: their area on the input surface / total input area;
//   degree = sum_t Omega_t / 4 pi, signed solid angle
//            Omega_t = 2 atan2(det(a,b,c), 1 + a.b + b.c + c.a)  (Van Oosterom-Strackee);
//   bijective iff nothing is flipped and the degree is 1;
//   min/max spherical triangle area = min/max |Omega_t| (unit sphere, steradians).
// The gate (map_passes_gate) decides whether the map may be used for resampling.
#include <Eigen/Core>

#include "host/analysis/selection.hpp"
#include "host/mesh/surface_mesh.hpp"

namespace cf::analysis {

struct MapQuality {
  index_t flipped = 0;
  real_t flipped_area_fraction = 0;
  real_t degree = 0;
  real_t min_spherical_area = 0;
  real_t max_spherical_area = 0;
  index_t zero_vertices = 0;  ///< vertices where the three eigenfunctions all vanish (S undefined)
  bool bijective = false;
};

struct MapGate {
  real_t max_flipped_area_fraction = 0;  ///< 0: strict (no flipped triangle)
  real_t degree_tolerance = 1e-6;        ///< |degree - 1| allowed
};

/// Builds S from a selection with status OK (throws NumericalError otherwise). Vertices where
/// the three values all vanish get S = (0,0,0) and are counted in map_quality.
MatX3r spherical_map(const Selection& sel);

/// face_area: #F input-surface triangle areas (triangle_areas).
MapQuality map_quality(const MatX3r& S, const MatX3i& F, const Eigen::VectorXd& face_area);

bool map_passes_gate(const MapQuality& q, const MapGate& gate = {});

}  // namespace cf::analysis
