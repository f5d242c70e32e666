// Convex hull by Qhull (libqhull_r, the reentrant C library: Barber, Dobkin & Huhdanpaa 1996),
// option "Qt": facets merged where the points are coplanar within Qhull's own precision
// estimate, then triangulated. Qhull's merging is what makes the hull robust on real surfaces of
// 10^5-10^6 nearly coplanar points.
#include "host/analysis/convex_hull.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "host/core/error.hpp"

extern "C" {
#include <libqhull_r/libqhull_r.h>
}

namespace cf::analysis {

namespace {

// Qhull's messages go to a memory stream so that a failure can quote them.
class ErrStream {
 public:
  ErrStream() : f_(open_memstream(&buf_, &len_)) {}
  ~ErrStream() {
    if (f_) std::fclose(f_);
    std::free(buf_);
  }
  ErrStream(const ErrStream&) = delete;
  ErrStream& operator=(const ErrStream&) = delete;
  FILE* file() const { return f_ ? f_ : stderr; }
  /// The first line of what Qhull wrote (its error code and summary), at most 300 characters.
  std::string first_line() {
    if (!f_) return {};
    std::fflush(f_);
    std::string s(buf_ ? buf_ : "", len_);
    const std::size_t a = s.find_first_not_of(" \n");
    if (a == std::string::npos) return {};
    s = s.substr(a, std::min(s.find('\n', a), a + 300) - a);
    return s;
  }

 private:
  char* buf_ = nullptr;
  std::size_t len_ = 0;
  FILE* f_;
};

// One Qhull run; frees everything Qhull allocated on every path.
class Qhull {
 public:
  explicit Qhull(FILE* err) { qh_zero(&qh_, err); }
  ~Qhull() {
    qh_freeqhull(&qh_, !qh_ALL);
    int curlong = 0, totlong = 0;
    qh_memfreeshort(&qh_, &curlong, &totlong);
  }
  Qhull(const Qhull&) = delete;
  Qhull& operator=(const Qhull&) = delete;
  int run(std::vector<double>& xyz, FILE* err) {
    char options[] = "qhull Qt";
    return qh_new_qhull(&qh_, 3, static_cast<int>(xyz.size() / 3), xyz.data(), False, options, nullptr, err);
  }
  qhT* get() { return &qh_; }

 private:
  qhT qh_;
};

}  // namespace

ConvexHull convex_hull(const MatX3r& P) {
  const index_t np = static_cast<index_t>(P.rows());
  if (np < 4) throw DataError("degenerate-points", "convex hull needs at least 4 points, got " + std::to_string(np));
  if (!P.allFinite()) throw DataError("degenerate-points", "convex hull: a point has a non-finite coordinate");
  const double maxabs = P.cwiseAbs().maxCoeff();
  const Eigen::RowVector3d lo = P.colwise().minCoeff(), hi = P.colwise().maxCoeff();
  if (!((hi - lo).maxCoeff() > 0)) throw DataError("degenerate-points", "convex hull: the points are all equal");
  // Qhull sees the points scaled by a power of two into [-2, 2] (exact: the same hull, and no
  // overflow in its determinants for points near 1e300 or underflow near 1e-300). Areas and
  // volumes are computed on the scaled points too and scaled back by 4^e and 8^e, which is
  // exact as well, so they equal the direct computation on P whenever that is representable.
  const int e = std::ilogb(maxabs);
  std::vector<double> xyz(static_cast<std::size_t>(np) * 3);
  for (index_t i = 0; i < np; ++i)
    for (int k = 0; k < 3; ++k) xyz[3 * static_cast<std::size_t>(i) + k] = std::ldexp(P(i, k), -e);

  ErrStream err;
  Qhull qh(err.file());
  const int code = qh.run(xyz, err.file());
  if (code == qh_ERRsingular) {
    throw DataError("degenerate-points",
                    "convex hull: the " + std::to_string(np) +
                        " points are coplanar or collinear (no 3-D hull; Qhull: " + err.first_line() + ")");
  }
  if (code == qh_ERRmem) throw std::bad_alloc();
  if (code != 0) {
    throw NumericalError("convex hull of " + std::to_string(np) + " points failed (Qhull exit code " +
                         std::to_string(code) + ": " + err.first_line() + ")");
  }

  // Triangles: a simplicial facet's vertex set (Qhull stores it by decreasing vertex id), with
  // two swapped unless toporient == qh_ORIENTclock, which orients every triangle
  // counter-clockwise seen from outside (checked by the tests: positive volume, closed outward
  // surface).
  qhT* q = qh.get();
  std::vector<std::array<index_t, 3>> tris;
  tris.reserve(static_cast<std::size_t>(q->num_facets));
  for (facetT* facet = q->facet_list; facet && facet->next; facet = facet->next) {
    if (qh_setsize(q, facet->vertices) != 3) {
      throw NumericalError("convex hull: Qhull returned a facet with " +
                           std::to_string(qh_setsize(q, facet->vertices)) + " vertices under option Qt");
    }
    std::array<index_t, 3> t{};
    for (int k = 0; k < 3; ++k) {
      const auto* v = static_cast<vertexT*>(facet->vertices->e[k].p);
      t[static_cast<std::size_t>(k)] = static_cast<index_t>(qh_pointid(q, v->point));
    }
    if (facet->toporient != qh_ORIENTclock) std::swap(t[0], t[1]);
    tris.push_back(t);
  }
  // Canonical order (each triangle rotated to start at its smallest index, then sorted), so
  // that the result and the summation order of area and volume do not depend on Qhull's
  // internal facet order.
  for (auto& t : tris) std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  std::sort(tris.begin(), tris.end());

  ConvexHull h;
  h.F.resize(static_cast<Eigen::Index>(tris.size()), 3);
  double area = 0, volume = 0;
  auto scaled = [&](index_t i) {
    const std::size_t r = 3 * static_cast<std::size_t>(i);
    return Eigen::Vector3d(xyz[r], xyz[r + 1], xyz[r + 2]);
  };
  for (std::size_t r = 0; r < tris.size(); ++r) {
    const auto& t = tris[r];
    const Eigen::Vector3d a = scaled(t[0]), b = scaled(t[1]), c = scaled(t[2]);
    area += 0.5 * (b - a).cross(c - a).norm();
    volume += a.dot(b.cross(c)) / 6.0;
    h.F.row(static_cast<Eigen::Index>(r)) << t[0], t[1], t[2];
  }
  h.area = std::ldexp(area, 2 * e);
  h.volume = std::ldexp(volume, 3 * e);
  if (!std::isfinite(h.area) || !std::isfinite(h.volume) || !(h.area > 0) || !(h.volume > 0)) {
    throw DataError("degenerate-points", fmt::format("convex hull: the points' magnitude (up to {:g}", maxabs) +
                                             ") makes the hull area or volume not representable as a double; "
                                             "rescale the points");
  }
  return h;
}

GlobalShape global_shape(const SurfaceMesh& s) { return global_shape(s, convex_hull(s.V)); }

GlobalShape global_shape(const SurfaceMesh& s, const ConvexHull& h) {
  GlobalShape g;
  for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
    const Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
    g.area += 0.5 * (b - a).cross(c - a).norm();
    g.volume += a.dot(b.cross(c)) / 6.0;
  }
  g.hull_area = h.area;
  g.hull_volume = h.volume;
  g.gyrification_index = h.area > 0 ? g.area / h.area : 0.0;
  return g;
}

}  // namespace cf::analysis
