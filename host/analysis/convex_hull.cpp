#include "host/analysis/convex_hull.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>
#include <vector>

#include "host/core/error.hpp"

namespace cf::analysis {

namespace {

struct Face {
  std::array<index_t, 3> v;
  std::array<index_t, 3> nbr;  // nbr[i]: face across edge v[i] -> v[(i+1)%3]
  Eigen::Vector3d n;
  double d = 0;
  std::vector<index_t> outside;
  index_t furthest = -1;
  double furthest_dist = 0;
  bool alive = true;
};

class Quickhull {
 public:
  explicit Quickhull(const MatX3r& P) : P_(P) {}

  ConvexHull run() {
    const index_t np = static_cast<index_t>(P_.rows());
    if (np < 4) throw DataError("degenerate-points", "convex hull needs at least 4 points");
    const Eigen::Vector3d lo = P_.colwise().minCoeff(), hi = P_.colwise().maxCoeff();
    eps_ = 1e-11 * (hi - lo).norm();
    if (!(eps_ > 0) || !std::isfinite(eps_))
      throw DataError("degenerate-points", "convex hull: points are all equal or not finite");
    initial_simplex();
    // Assign points.
    std::vector<index_t> all;
    all.reserve(np);
    for (index_t i = 0; i < np; ++i)
      if (i != s_[0] && i != s_[1] && i != s_[2] && i != s_[3]) all.push_back(i);
    assign(all, {0, 1, 2, 3});
    std::vector<index_t> stack = {0, 1, 2, 3};
    while (!stack.empty()) {
      const index_t f = stack.back();
      stack.pop_back();
      if (!faces_[f].alive || faces_[f].outside.empty()) continue;
      add_point(f, stack);
    }
    ConvexHull h;
    index_t alive = 0;
    for (const Face& f : faces_) alive += f.alive;
    h.F.resize(alive, 3);
    index_t r = 0;
    for (const Face& f : faces_) {
      if (!f.alive) continue;
      const Eigen::Vector3d a = P_.row(f.v[0]), b = P_.row(f.v[1]), c = P_.row(f.v[2]);
      h.area += 0.5 * (b - a).cross(c - a).norm();
      h.volume += a.dot(b.cross(c)) / 6.0;
      h.F.row(r++) << f.v[0], f.v[1], f.v[2];
    }
    return h;
  }

 private:
  Eigen::Vector3d pt(index_t i) const { return P_.row(i).transpose(); }
  double dist(const Face& f, index_t i) const { return f.n.dot(pt(i)) - f.d; }

  index_t make_face(index_t a, index_t b, index_t c) {
    Face f;
    f.v = {a, b, c};
    f.nbr = {-1, -1, -1};
    const Eigen::Vector3d n = (pt(b) - pt(a)).cross(pt(c) - pt(a));
    const double len = n.norm();
    f.n = len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
    f.d = f.n.dot(pt(a));
    faces_.push_back(std::move(f));
    return static_cast<index_t>(faces_.size()) - 1;
  }

  void initial_simplex() {
    const index_t np = static_cast<index_t>(P_.rows());
    // Extreme points along the axes; the farthest pair among them.
    std::array<index_t, 6> ext{};
    for (int d = 0; d < 3; ++d) {
      Eigen::Index imin, imax;
      P_.col(d).minCoeff(&imin);
      P_.col(d).maxCoeff(&imax);
      ext[2 * d] = static_cast<index_t>(imin);
      ext[2 * d + 1] = static_cast<index_t>(imax);
    }
    double best = -1;
    for (int i = 0; i < 6; ++i)
      for (int j = i + 1; j < 6; ++j) {
        const double dd = (pt(ext[i]) - pt(ext[j])).squaredNorm();
        if (dd > best) {
          best = dd;
          s_[0] = ext[i];
          s_[1] = ext[j];
        }
      }
    const Eigen::Vector3d a = pt(s_[0]), u = (pt(s_[1]) - a).normalized();
    best = -1;
    for (index_t i = 0; i < np; ++i) {
      const Eigen::Vector3d w = pt(i) - a;
      const double dd = (w - w.dot(u) * u).squaredNorm();
      if (dd > best) {
        best = dd;
        s_[2] = i;
      }
    }
    if (std::sqrt(best) <= eps_) throw DataError("degenerate-points", "convex hull: the points are collinear");
    const Eigen::Vector3d n = (pt(s_[1]) - a).cross(pt(s_[2]) - a).normalized();
    best = -1;
    for (index_t i = 0; i < np; ++i) {
      const double dd = std::abs(n.dot(pt(i) - a));
      if (dd > best) {
        best = dd;
        s_[3] = i;
      }
    }
    if (best <= eps_) throw DataError("degenerate-points", "convex hull: the points are coplanar");
    // Orient so that s3 is below face (s0, s1, s2).
    if (n.dot(pt(s_[3]) - a) > 0) std::swap(s_[1], s_[2]);
    const index_t p0 = s_[0], p1 = s_[1], p2 = s_[2], p3 = s_[3];
    make_face(p0, p1, p2);
    make_face(p0, p3, p1);
    make_face(p1, p3, p2);
    make_face(p2, p3, p0);
    link_all_initial();
  }

  void link_all_initial() {
    for (index_t f = 0; f < 4; ++f)
      for (int i = 0; i < 3; ++i) {
        const index_t a = faces_[f].v[i], b = faces_[f].v[(i + 1) % 3];
        for (index_t g = 0; g < 4; ++g) {
          if (g == f) continue;
          for (int j = 0; j < 3; ++j)
            if (faces_[g].v[j] == b && faces_[g].v[(j + 1) % 3] == a) faces_[f].nbr[i] = g;
        }
      }
  }

  void assign(const std::vector<index_t>& pts, const std::vector<index_t>& cand) {
    for (index_t p : pts)
      for (index_t f : cand) {
        Face& F = faces_[f];
        const double dd = dist(F, p);
        if (dd > eps_) {
          F.outside.push_back(p);
          if (dd > F.furthest_dist) {
            F.furthest_dist = dd;
            F.furthest = p;
          }
          break;
        }
      }
  }

  void add_point(index_t f0, std::vector<index_t>& stack) {
    const index_t p = faces_[f0].furthest;
    // Visible set by breadth from f0.
    std::vector<index_t> visible = {f0};
    visited_.resize(faces_.size(), 0);
    visited_[f0] = 1;
    for (size_t q = 0; q < visible.size(); ++q) {
      const Face& F = faces_[visible[q]];
      for (int i = 0; i < 3; ++i) {
        const index_t g = F.nbr[i];
        if (g < 0 || visited_[g]) continue;
        if (dist(faces_[g], p) > eps_) {
          visited_[g] = 1;
          visible.push_back(g);
        }
      }
    }
    // Horizon edges: (a -> b) of a visible face whose neighbour is not visible.
    struct Edge {
      index_t a, b, out;
    };
    std::vector<Edge> horizon;
    for (index_t f : visible)
      for (int i = 0; i < 3; ++i) {
        const index_t g = faces_[f].nbr[i];
        if (!visited_[g]) horizon.push_back({faces_[f].v[i], faces_[f].v[(i + 1) % 3], g});
      }
    std::unordered_map<index_t, index_t> by_start, by_end;
    std::vector<index_t> created;
    created.reserve(horizon.size());
    for (const Edge& e : horizon) {
      const index_t nf = make_face(e.a, e.b, p);
      visited_.push_back(0);
      created.push_back(nf);
      if (!by_start.emplace(e.a, nf).second || !by_end.emplace(e.b, nf).second)
        throw NumericalError("convex hull: inconsistent horizon at point " + std::to_string(p) +
                             " (nearly coplanar points beyond the tolerance)");
      Face& out = faces_[e.out];
      faces_[nf].nbr[0] = e.out;
      for (int j = 0; j < 3; ++j)
        if (out.v[j] == e.b && out.v[(j + 1) % 3] == e.a) out.nbr[j] = nf;
    }
    for (index_t nf : created) {
      Face& F = faces_[nf];
      auto s = by_start.find(F.v[1]);
      auto t = by_end.find(F.v[0]);
      if (s == by_start.end() || t == by_end.end())
        throw NumericalError("convex hull: open horizon at point " + std::to_string(p));
      F.nbr[1] = s->second;
      F.nbr[2] = t->second;
    }
    std::vector<index_t> orphans;
    for (index_t f : visible) {
      Face& F = faces_[f];
      F.alive = false;
      for (index_t q : F.outside)
        if (q != p) orphans.push_back(q);
      F.outside.clear();
      F.outside.shrink_to_fit();
    }
    for (index_t f : visible) visited_[f] = 0;
    assign(orphans, created);
    for (index_t nf : created)
      if (!faces_[nf].outside.empty()) stack.push_back(nf);
  }

  const MatX3r& P_;
  double eps_ = 0;
  std::array<index_t, 4> s_{};
  std::vector<Face> faces_;
  std::vector<char> visited_;
};

}  // namespace

ConvexHull convex_hull(const MatX3r& P) { return Quickhull(P).run(); }

GlobalShape global_shape(const SurfaceMesh& s) {
  GlobalShape g;
  for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
    const Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
    g.area += 0.5 * (b - a).cross(c - a).norm();
    g.volume += a.dot(b.cross(c)) / 6.0;
  }
  const ConvexHull h = convex_hull(s.V);
  g.hull_area = h.area;
  g.hull_volume = h.volume;
  g.gyrification_index = h.area > 0 ? g.area / h.area : 0.0;
  return g;
}

}  // namespace cf::analysis
