#pragma once
// The range of coordinates the toolkit accepts, in the file's own units (checked by the readers
// and validators before anything is computed from the positions).
#include <optional>
#include <string>

#include "host/mesh/tet_mesh.hpp"

namespace cf {

/// Every coordinate magnitude must be at most kMaxAbsCoordinate, and the largest side of the
/// bounding box at least kMinExtent. Inside these bounds volumes (extent^3), areas and the
/// squared quantities of the quality measures stay far from double overflow (1.8e308) and
/// underflow (2.2e-308) in input units, and every real mesh fits (a brain of 0.1 m is 1e8 in nm
/// and 1e-4 in km). A value outside them is a corrupt node or absurd units.
inline constexpr double kMaxAbsCoordinate = 1e15;
inline constexpr double kMinExtent = 1e-15;

/// The first violation of the bounds in X (#n x 3), if any.
///   extent == false: row `row` has |X(row, axis)| = |value| > kMaxAbsCoordinate.
///   extent == true:  the bounding box's largest side `value` (along `axis`, between rows `row`
///                    (maximum) and `row2` (minimum)) is below kMinExtent.
struct CoordinateRangeIssue {
  bool extent = false;
  index_t row = 0, row2 = 0;
  int axis = 0;
  double value = 0;
};
std::optional<CoordinateRangeIssue> find_coordinate_range_issue(const MatX3r& X);

/// The message body for an issue, after the name of the entity (`row_name` names issue.row,
/// `row2_name` issue.row2), e.g. "has coordinate x = 1e+308, beyond +-1e+15 ...".
std::string describe_coordinate_range_issue(const CoordinateRangeIssue& issue, const std::string& row2_name);

}  // namespace cf
