#pragma once
// Normalisation of model.md §2: c = mean node position, s = max over axes and nodes of
// |x - c| on that axis, x' = (x - c) / s. No axis permutation or reflection (the reference
// codes' permutation makes every volume negative). (c, s) are kept so outputs can be written
// in input units: x = c + s R x', with R the rotation (the identity: normalize_mesh never
// rotates; it is stored so a reader applies the general formula).
#include <Eigen/Core>
#include <string>

#include "host/mesh/tet_mesh.hpp"

namespace cf {

struct Normalization {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();        ///< c, input units
  real_t scale = 1.0;                                      ///< s, input units per normalised unit
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< R (identity: no rotation applied)
  Eigen::Vector3d to_normalized(const Eigen::Vector3d& x) const { return rotation.transpose() * (x - center) / scale; }
  Eigen::Vector3d to_input(const Eigen::Vector3d& xn) const { return center + scale * (rotation * xn); }
};

/// Length unit of an input file's coordinates, when its format fixes one: "mm" for the
/// surfaces of imaging tools (GIFTI .gii, whose NIFTI spaces are in mm, and FreeSurfer
/// surfaces, named [lr]h.<name>); "unknown" otherwise (tet mesh formats carry no unit).
std::string input_length_units(const std::string& path);

/// Computes (c, s) from the nodes (throws DataError if all nodes coincide).
Normalization compute_normalization(const MatX3r& nodes);

/// Applies x' = (x - c)/s in place and returns (c, s).
Normalization normalize_mesh(TetMesh& mesh);

/// Maps positions (#n x 3) from normalised back to input units and frame (x = c + s R x'),
/// in place.
void denormalize_positions(MatX3r& x, const Normalization& n);

}  // namespace cf
