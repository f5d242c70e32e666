#pragma once
// Pearson correlation of two textures on the same vertices (#V each), two-pass (means first,
// then centred sums), clamped to [-1, 1].
//   plain:          r = sum (x-xbar)(y-ybar) / sqrt(sum (x-xbar)^2 sum (y-ybar)^2)  (the paper)
//   area-weighted:  the same with weights w_i (e.g. lumped vertex areas) in every sum and mean.
// A constant texture (zero variance) or a NaN gives r = NaN and ok = false with a status.
#include <Eigen/Core>
#include <string>

namespace cf::analysis {

struct Correlation {
  double r = 0;
  bool ok = false;
  std::string status;  ///< "OK", "CONSTANT" (a texture has zero variance), "NONFINITE", "SIZE"
};

Correlation pearson(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& y);

/// w: #V non-negative weights with positive sum.
Correlation pearson_weighted(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& y,
                             const Eigen::Ref<const Eigen::VectorXd>& w);

}  // namespace cf::analysis
