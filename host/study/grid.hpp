#pragma once
// The perturbation grid of the study (seed paper, section II.C): members (a, b) with
// M_ab = diag(a, b, 1/(ab)), applied to the normalised reference mesh about its centre.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace cf {

/// Values start, start + step, ..., up to stop (inclusive within 1e-9 * step), or an explicit
/// list. The paper: start 0.9, stop 1.1, step 0.02 (11 values).
struct AxisRange {
  std::vector<double> values;
  static AxisRange from_range(double start, double stop, double step);  ///< UsageError on bad input
};

/// One member of the study.
struct Member {
  int index = 0;  ///< 0-based member number: ia * nb + ib (the Slurm array index)
  int ia = 0, ib = 0;
  double a = 1, b = 1;
  /// "a0.9000_b1.0200": stable across reruns, used in file names.
  std::string name() const;
  /// M_ab = diag(a, b, 1/(ab)).
  Eigen::Matrix3d M() const;
  bool is_reference() const;  ///< a == b == 1 (within 1e-12)
};

struct StudyGrid {
  AxisRange a, b;
  std::vector<Member> members() const;  ///< row-major in (ia, ib)
  int size() const { return static_cast<int>(a.values.size() * b.values.size()); }
  /// Index of the reference member (a = b = 1); UsageError when the grid lacks it (the
  /// comparison needs S_ref = S_{1,1}).
  int reference_index() const;
};

}  // namespace cf
