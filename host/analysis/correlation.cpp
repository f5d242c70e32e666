#include "host/analysis/correlation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cf::analysis {

namespace {
Correlation finish(double sxy, double sxx, double syy) {
  Correlation c;
  if (!std::isfinite(sxy) || !std::isfinite(sxx) || !std::isfinite(syy)) {
    c.r = std::numeric_limits<double>::quiet_NaN();
    c.status = "NONFINITE";
    return c;
  }
  if (!(sxx > 0) || !(syy > 0)) {
    c.r = std::numeric_limits<double>::quiet_NaN();
    c.status = "CONSTANT";
    return c;
  }
  c.r = std::clamp(sxy / std::sqrt(sxx * syy), -1.0, 1.0);
  c.ok = true;
  c.status = "OK";
  return c;
}
Correlation size_error() {
  Correlation c;
  c.r = std::numeric_limits<double>::quiet_NaN();
  c.status = "SIZE";
  return c;
}
}  // namespace

Correlation pearson(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& y) {
  const Eigen::Index n = x.size();
  if (n != y.size() || n < 2) return size_error();
  const double mx = x.mean(), my = y.mean();
  double sxy = 0, sxx = 0, syy = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double dx = x[i] - mx, dy = y[i] - my;
    sxy += dx * dy;
    sxx += dx * dx;
    syy += dy * dy;
  }
  return finish(sxy, sxx, syy);
}

Correlation pearson_weighted(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& y,
                             const Eigen::Ref<const Eigen::VectorXd>& w) {
  const Eigen::Index n = x.size();
  if (n != y.size() || n != w.size() || n < 2) return size_error();
  const double W = w.sum();
  if (!(W > 0)) return size_error();
  const double mx = w.dot(x) / W, my = w.dot(y) / W;
  double sxy = 0, sxx = 0, syy = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double dx = x[i] - mx, dy = y[i] - my;
    sxy += w[i] * dx * dy;
    sxx += w[i] * dx * dx;
    syy += w[i] * dy * dy;
  }
  return finish(sxy, sxx, syy);
}

}  // namespace cf::analysis
