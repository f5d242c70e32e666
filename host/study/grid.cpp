#include "host/study/grid.hpp"

#include <cmath>
#include <cstdio>

#include "host/core/error.hpp"

namespace cf {

AxisRange AxisRange::from_range(double start, double stop, double step) {
  if (!(std::isfinite(start) && std::isfinite(stop) && std::isfinite(step)))
    throw UsageError("grid range must be finite numbers");
  if (!(start > 0) || !(stop > 0)) throw UsageError("grid values must be > 0 (they scale the mesh axes)");
  if (stop < start) throw UsageError("grid range stop < start");
  AxisRange r;
  if (stop == start) {
    r.values = {start};
    return r;
  }
  if (!(step > 0)) throw UsageError("grid step must be > 0");
  const double n = (stop - start) / step;
  if (n > 10000) throw UsageError("grid range has more than 10000 values");
  const long count = static_cast<long>(std::floor(n + 1e-9)) + 1;
  // Rounded to 12 decimals so 0.9 + 5 * 0.02 is exactly 1.0 (the reference member) and names
  // are stable.
  for (long i = 0; i < count; ++i)
    r.values.push_back(std::round((start + static_cast<double>(i) * step) * 1e12) / 1e12);
  return r;
}

std::string Member::name() const {
  char buf[64];
  std::snprintf(buf, sizeof buf, "a%.4f_b%.4f", a, b);
  return buf;
}

Eigen::Matrix3d Member::M() const {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m(0, 0) = a;
  m(1, 1) = b;
  m(2, 2) = 1.0 / (a * b);
  return m;
}

bool Member::is_reference() const { return std::abs(a - 1) < 1e-12 && std::abs(b - 1) < 1e-12; }

std::vector<Member> StudyGrid::members() const {
  std::vector<Member> out;
  const int nb = static_cast<int>(b.values.size());
  for (int i = 0; i < static_cast<int>(a.values.size()); ++i)
    for (int j = 0; j < nb; ++j) {
      Member m;
      m.ia = i;
      m.ib = j;
      m.index = i * nb + j;
      m.a = a.values[static_cast<size_t>(i)];
      m.b = b.values[static_cast<size_t>(j)];
      out.push_back(m);
    }
  return out;
}

int StudyGrid::reference_index() const {
  for (const Member& m : members())
    if (m.is_reference()) return m.index;
  throw UsageError(
      "the grid has no member with a = b = 1: the reference simulation S_ref = S_{1,1} is needed "
      "for every comparison; include 1.0 in both grid.a and grid.b");
}

}  // namespace cf
