#include "host/mesh/coordinate_range.hpp"

#include <fmt/format.h>

#include <cmath>

namespace cf {

std::optional<CoordinateRangeIssue> find_coordinate_range_issue(const MatX3r& X) {
  const Eigen::Index n = X.rows();
  if (n == 0) return std::nullopt;
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      if (!(std::abs(X(i, k)) <= kMaxAbsCoordinate)) {
        CoordinateRangeIssue c;
        c.row = static_cast<index_t>(i);
        c.axis = k;
        c.value = X(i, k);
        return c;
      }
  CoordinateRangeIssue best;
  best.extent = true;
  best.value = -1;
  for (int k = 0; k < 3; ++k) {
    Eigen::Index imin = 0, imax = 0;
    const double lo = X.col(k).minCoeff(&imin), hi = X.col(k).maxCoeff(&imax);
    if (hi - lo > best.value) {
      best.value = hi - lo;
      best.axis = k;
      best.row = static_cast<index_t>(imax);
      best.row2 = static_cast<index_t>(imin);
    }
  }
  if (n > 1 && best.value < kMinExtent) return best;
  return std::nullopt;
}

std::string describe_coordinate_range_issue(const CoordinateRangeIssue& c, const std::string& row2_name) {
  const char axis = static_cast<char>('x' + c.axis);
  if (!c.extent) {
    return fmt::format(
        "has coordinate {} = {:g}, beyond +-{:g} (file units): the node is corrupt or the units are absurd; fix "
        "the node, or rescale the whole mesh (e.g. to mm)",
        axis, c.value, kMaxAbsCoordinate);
  }
  return fmt::format(
      "and {} span the largest side of the bounding box, {:g} along {} (file units), below the minimum extent "
      "{:g}: the mesh is collapsed or in absurd units; rescale it (e.g. to mm)",
      row2_name, c.value, axis, kMinExtent);
}

}  // namespace cf
