#include "host/study/grid.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "host/core/error.hpp"

namespace cf {

AxisRange AxisRange::from_range(double start, double stop, double step, bool positive) {
  if (!(std::isfinite(start) && std::isfinite(stop) && std::isfinite(step)))
    throw UsageError("grid range must be finite numbers");
  if (positive && (!(start > 0) || !(stop > 0))) throw UsageError("grid values must be > 0 (they scale the mesh axes)");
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
  for (long i = 0; i < count; ++i) {
    const double x = start + static_cast<double>(i) * step;
    // a and b: rounded to 12 decimals so 0.9 + 5 * 0.02 is exactly 1.0 (the reference member)
    // and names are stable. Model keys (any magnitude): rounded to 12 significant digits, so
    // 0.03 + 2 * 0.006 is 0.042 and the member is named H0=0.042.
    r.values.push_back(positive ? std::round(x * 1e12) / 1e12
                                : std::strtod(fmt::format("{:.12g}", x).c_str(), nullptr));
  }
  return r;
}

std::string Member::name() const {
  if (!label.empty()) return label;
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

const char* to_string(GridCombine c) { return c == GridCombine::Zip ? "zip" : "product"; }

std::vector<GridAxis> StudyGrid::all_axes() const {
  if (!axes.empty()) return axes;
  return {GridAxis{"a", a.values}, GridAxis{"b", b.values}};
}

bool StudyGrid::is_ab() const {
  if (axes.empty()) return true;
  return combine == GridCombine::Product && axes.size() == 2 && axes[0].key == "a" && axes[1].key == "b";
}

std::vector<size_t> StudyGrid::shape() const {
  const std::vector<GridAxis> ax = all_axes();
  if (combine == GridCombine::Zip) return {ax.empty() ? 0 : ax.front().values.size()};
  std::vector<size_t> s;
  for (const GridAxis& x : ax) s.push_back(x.values.size());
  return s;
}

int StudyGrid::size() const {
  size_t n = 1;
  for (size_t s : shape()) n *= s;
  return static_cast<int>(n);
}

namespace {

// The name parts of a grid that is not the (a, b) study: each axis' last key part, or its full
// key when another axis has the same last part (mechanics.a beside the perturbation a).
std::vector<std::string> short_keys(const std::vector<GridAxis>& ax) {
  auto last = [](const std::string& k) {
    const auto dot = k.rfind('.');
    return dot == std::string::npos ? k : k.substr(dot + 1);
  };
  std::vector<std::string> out;
  for (size_t i = 0; i < ax.size(); ++i) {
    const std::string s = last(ax[i].key);
    bool shared = false;
    for (size_t j = 0; j < ax.size(); ++j) shared |= j != i && last(ax[j].key) == s;
    out.push_back(shared ? ax[i].key : s);
  }
  return out;
}

}  // namespace

std::vector<Member> StudyGrid::members() const {
  const std::vector<GridAxis> ax = all_axes();
  const bool ab = is_ab();
  const std::vector<std::string> shorts = short_keys(ax);
  const int n = size();
  std::vector<Member> out;
  out.reserve(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    Member m;
    m.index = k;
    m.pos.assign(ax.size(), 0);
    if (combine == GridCombine::Zip) {
      m.pos.assign(ax.size(), k);
    } else {
      int rest = k;
      for (size_t i = ax.size(); i-- > 0;) {
        const int ni = static_cast<int>(ax[i].values.size());
        m.pos[i] = rest % ni;
        rest /= ni;
      }
    }
    std::string label;
    for (size_t i = 0; i < ax.size(); ++i) {
      const double v = ax[i].values[static_cast<size_t>(m.pos[i])];
      m.values.push_back(v);
      if (ax[i].key == "a") {
        m.a = v;
        m.ia = m.pos[i];
      } else if (ax[i].key == "b") {
        m.b = v;
        m.ib = m.pos[i];
      } else {
        m.params.emplace_back(ax[i].key, v);
      }
      if (!ab) label += fmt::format("{}{}={}", label.empty() ? "" : "_", shorts[i], v);
    }
    m.label = label;
    out.push_back(std::move(m));
  }
  return out;
}

int StudyGrid::reference_index() const {
  const std::vector<Member> ms = members();
  if (reference.empty()) {
    for (const Member& m : ms)
      if (m.is_reference()) return m.index;
    throw UsageError(
        "the grid has no member with a = b = 1: the reference simulation S_ref = S_{1,1} is needed "
        "for every comparison; include 1.0 in both grid.a and grid.b");
  }
  const std::vector<GridAxis> ax = all_axes();
  auto same = [](double x, double y) { return std::abs(x - y) <= 1e-12 * std::max(1.0, std::abs(y)); };
  for (const Member& m : ms) {
    bool all = m.values.size() == reference.size();
    for (size_t i = 0; all && i < reference.size(); ++i) all = same(m.values[i], reference[i]);
    if (all) return m.index;
  }
  std::string want;
  for (size_t i = 0; i < ax.size() && i < reference.size(); ++i)
    want += fmt::format("{}{} = {}", want.empty() ? "" : ", ", ax[i].key, reference[i]);
  throw UsageError(
      fmt::format("the reference member ({}) is not a grid point{}: every member is compared with it; add its values "
                  "to the axes or name a grid point in [grid.reference]",
                  want, combine == GridCombine::Zip ? " (zip: the same position on every axis)" : ""));
}

}  // namespace cf
