#pragma once
// Normalisation of model.md §2: c = mean node position, s = max over axes and nodes of
// |x - c| on that axis, x' = (x - c) / s. No axis permutation or reflection (the reference
// codes' permutation makes every volume negative). (c, s) are kept so outputs can be written
// in input units: x = c + s x'.
#include <Eigen/Core>

#include "host/mesh/tet_mesh.hpp"

namespace cf {

struct Normalization {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< c, input units
  real_t scale = 1.0;                                ///< s, input units per normalised unit
};

/// Computes (c, s) from the nodes (throws DataError if all nodes coincide).
Normalization compute_normalization(const MatX3r& nodes);

/// Applies x' = (x - c)/s in place and returns (c, s).
Normalization normalize_mesh(TetMesh& mesh);

/// Maps positions (#n x 3) from normalised back to input units, in place.
void denormalize_positions(MatX3r& x, const Normalization& n);

}  // namespace cf
