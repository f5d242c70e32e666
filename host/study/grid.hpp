#pragma once
// The grid of a study: its axes and members (docs/configuration.md, [grid]).
//
// An axis is either the perturbation a or b of the seed paper (section II.C: members (a, b) with
// M_ab = diag(a, b, 1/(ab)), applied to the normalised reference mesh about its centre) or a model
// key of the simulation's config ("growth.H0", "mechanics.K", ...; host/sim/sim_config.hpp). Axes
// combine as a product (every combination; member index row-major over the axes, the last axis
// fastest) or a zip (the i-th value of every axis). The seed paper's study is the product of the
// axes a and b ("the (a, b) study"): its members keep the names "a0.9000_b1.0200" and its summary
// the [ns, na, nb] layout.
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace cf {

/// Values start, start + step, ..., up to stop (inclusive within 1e-9 * step), or an explicit
/// list. The paper: start 0.9, stop 1.1, step 0.02 (11 values).
struct AxisRange {
  std::vector<double> values;
  /// UsageError on bad input. `positive`: values must be > 0 (a and b scale the mesh axes).
  static AxisRange from_range(double start, double stop, double step, bool positive = true);
};

/// One axis of the grid.
struct GridAxis {
  std::string key;  ///< "a", "b" (the perturbation) or a model key "section.key"
  std::vector<double> values;
  bool perturbation() const { return key == "a" || key == "b"; }
  bool operator==(const GridAxis&) const = default;
};

enum class GridCombine { Product, Zip };

/// One member of the study.
struct Member {
  int index = 0;       ///< 0-based member number (the Slurm array index): row-major over the axes
  int ia = 0, ib = 0;  ///< positions along the a and b axes (0 when the grid has no such axis)
  double a = 1, b = 1;
  std::vector<int> pos;        ///< position along each axis (product; zip: the same on every axis)
  std::vector<double> values;  ///< the value of each axis
  /// The model keys' values (axis order): applied to the study's resolved model config.
  std::vector<std::pair<std::string, double>> params;
  std::string label;  ///< the name of a member of a grid that is not the (a, b) study
  /// (a, b) study: "a0.9000_b1.0200"; other grids "H0=0.042_a=1" (each axis' last key part and
  /// its value in shortest round-trip form, the full key where two axes share the last part).
  /// Stable across reruns, used in file names.
  std::string name() const;
  /// M_ab = diag(a, b, 1/(ab)).
  Eigen::Matrix3d M() const;
  bool is_reference() const;  ///< a == b == 1 (within 1e-12)
};

struct StudyGrid {
  /// The (a, b) study's axes when `axes` is empty (the [grid] a/b keys).
  AxisRange a, b;
  /// The axes in config order ([[grid.axis]]); empty: the axes a and b above.
  std::vector<GridAxis> axes;
  GridCombine combine = GridCombine::Product;
  /// The reference member's value on each axis of all_axes(); empty: a = b = 1.
  std::vector<double> reference;

  /// `axes`, or {a, b} when it is empty.
  std::vector<GridAxis> all_axes() const;
  /// The product of the axes "a" then "b": the seed paper's study.
  bool is_ab() const;
  /// Summary array shape after the snapshot dimension: n1 x n2 x ... (product), or {members} (zip).
  std::vector<size_t> shape() const;
  std::vector<Member> members() const;  ///< in index order
  int size() const;
  /// Index of the reference member; UsageError when the grid lacks it (every member is compared
  /// with it).
  int reference_index() const;
};

/// "combine" as the summary spells it: "product" or "zip".
const char* to_string(GridCombine c);

}  // namespace cf
