#include "host/mesh/normalize.hpp"

#include <cmath>

#include "host/core/error.hpp"
#include "host/mesh/coordinate_range.hpp"

namespace cf {

Normalization compute_normalization(const MatX3r& nodes) {
  if (nodes.rows() == 0) throw DataError("empty", "cannot normalise an empty mesh");
  // Inside the accepted range the mean cannot overflow and s cannot underflow (the readers and
  // validators refuse the rest with the file named; this guards direct callers).
  if (const auto issue = find_coordinate_range_issue(nodes)) {
    throw DataError("coordinate-range", "cannot normalise: node " + std::to_string(issue->row + 1) + " (1-based) " +
                                            describe_coordinate_range_issue(
                                                *issue, "node " + std::to_string(issue->row2 + 1) + " (1-based)"));
  }
  Normalization n;
  n.center = nodes.colwise().mean().transpose();
  real_t s = 0;
  for (Eigen::Index i = 0; i < nodes.rows(); ++i)
    for (int k = 0; k < 3; ++k) s = std::max(s, std::abs(nodes(i, k) - n.center(k)));
  if (!(s > 0) || !std::isfinite(s)) {
    throw DataError("degenerate", "all nodes coincide (or coordinates are not finite): nothing to normalise");
  }
  n.scale = s;
  return n;
}

Normalization normalize_mesh(TetMesh& mesh) {
  Normalization n = compute_normalization(mesh.nodes);
  const Eigen::RowVector3d c = n.center.transpose();
  for (Eigen::Index i = 0; i < mesh.nodes.rows(); ++i) mesh.nodes.row(i) = (mesh.nodes.row(i) - c) / n.scale;
  return n;
}

void denormalize_positions(MatX3r& x, const Normalization& n) {
  const Eigen::RowVector3d c = n.center.transpose();
  for (Eigen::Index i = 0; i < x.rows(); ++i) x.row(i) = c + n.scale * x.row(i);
}

}  // namespace cf
