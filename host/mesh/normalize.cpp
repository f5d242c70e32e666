#include "host/mesh/normalize.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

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
  if (n.rotation == Eigen::Matrix3d::Identity()) {
    for (Eigen::Index i = 0; i < x.rows(); ++i) x.row(i) = c + n.scale * x.row(i);
    return;
  }
  const Eigen::Matrix3d Rt = n.rotation.transpose();
  for (Eigen::Index i = 0; i < x.rows(); ++i) x.row(i) = c + n.scale * (x.row(i) * Rt);
}

std::string input_length_units(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char ch) { return std::tolower(ch); });
  const auto ends_with = [&](const std::string& e) {
    return name.size() >= e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0;
  };
  if (ends_with(".gii")) return "mm";
  for (const char* e : {".mesh", ".msh", ".vtu", ".vtk", ".off", ".stl", ".ply", ".h5"})
    if (ends_with(e)) return "unknown";
  if (name.size() > 3 && (name.rfind("lh.", 0) == 0 || name.rfind("rh.", 0) == 0)) return "mm";
  return "unknown";
}

}  // namespace cf
