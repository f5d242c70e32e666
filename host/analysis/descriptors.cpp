#include "host/analysis/descriptors.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "host/core/error.hpp"
#include "host/mesh/row_kdtree.hpp"

namespace cf::analysis {

namespace {

// Meyer et al. 2003 mixed Voronoi area of each corner of triangle (a, b, c): the Voronoi area
// for a non-obtuse triangle, else half the area at the obtuse corner and a quarter at the others.
Eigen::Vector3d corner_mixed_areas(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d p[3] = {a, b, c};
  const double area = 0.5 * (b - a).cross(c - a).norm();
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  if (!(area > 0)) return w;
  double cot[3];
  int obtuse = -1;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d u = p[(i + 1) % 3] - p[i], v = p[(i + 2) % 3] - p[i];
    const double d = u.dot(v);
    if (d < 0) obtuse = i;
    cot[i] = d / (2.0 * area);  // cot of the angle at corner i (|u x v| = 2 area)
  }
  if (obtuse >= 0) {
    for (int i = 0; i < 3; ++i) w[i] = i == obtuse ? area / 2 : area / 4;
    return w;
  }
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    // Voronoi area at i: (|ik|^2 cot(angle at j) + |ij|^2 cot(angle at k)) / 8
    w[i] = ((p[k] - p[i]).squaredNorm() * cot[j] + (p[j] - p[i]).squaredNorm() * cot[k]) / 8.0;
  }
  return w;
}

// An orthonormal tangent frame (t1, t2) with t1 x t2 = n (Duff et al. 2017, branchless ONB).
void tangent_frame(const Eigen::Vector3d& n, Eigen::Vector3d& t1, Eigen::Vector3d& t2) {
  const double sign = std::copysign(1.0, n.z());
  const double a = -1.0 / (sign + n.z());
  const double b = n.x() * n.y() * a;
  t1 = Eigen::Vector3d(1.0 + sign * n.x() * n.x() * a, sign * b, -sign * n.x());
  t2 = Eigen::Vector3d(b, sign + n.y() * n.y() * a, -n.y());
}

// Per-face curvature tensor in the face frame (u, v) with face normal w.
struct FaceTensor {
  Eigen::Vector3d u, v, w;
  double e = 0, f = 0, g = 0;  // II = [[e, f], [f, g]]
  bool ok = false;
};

}  // namespace

PrincipalCurvatures principal_curvatures(const SurfaceMesh& s, const MatX3r& N) {
  const Eigen::Index nv = s.V.rows(), nf = s.F.rows();
  std::vector<FaceTensor> ft(static_cast<size_t>(nf));
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> wc(nf, 3);
#pragma omp parallel for schedule(static)
  for (Eigen::Index t = 0; t < nf; ++t) {
    FaceTensor& T = ft[static_cast<size_t>(t)];
    const Eigen::Vector3d p[3] = {s.V.row(s.F(t, 0)), s.V.row(s.F(t, 1)), s.V.row(s.F(t, 2))};
    const Eigen::Vector3d n[3] = {N.row(s.F(t, 0)), N.row(s.F(t, 1)), N.row(s.F(t, 2))};
    wc.row(t) = corner_mixed_areas(p[0], p[1], p[2]).transpose();
    const Eigen::Vector3d fn = (p[1] - p[0]).cross(p[2] - p[0]);
    const double len = fn.norm(), e0 = (p[2] - p[1]).norm();
    if (!(len > 0) || !(e0 > 0)) continue;
    T.w = fn / len;
    T.u = (p[2] - p[1]) / e0;
    T.v = T.w.cross(T.u);
    // Least squares over the three edges (opposite corner i: from corner i+1 to corner i+2).
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d e = p[(i + 2) % 3] - p[(i + 1) % 3], dn = n[(i + 2) % 3] - n[(i + 1) % 3];
      const double eu = e.dot(T.u), ev = e.dot(T.v);
      const Eigen::Vector3d r1(eu, ev, 0), r2(0, eu, ev);
      A += r1 * r1.transpose() + r2 * r2.transpose();
      b += r1 * dn.dot(T.u) + r2 * dn.dot(T.v);
    }
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0)) continue;
    const Eigen::Vector3d x = ldlt.solve(b);
    T.e = x[0];
    T.f = x[1];
    T.g = x[2];
    T.ok = x.allFinite();
  }
  // Vertex -> incident faces (CSR, faces ascending: the sums below run in a fixed order).
  std::vector<index_t> off(static_cast<size_t>(nv) + 1, 0), inc(static_cast<size_t>(3 * nf));
  for (Eigen::Index t = 0; t < nf; ++t)
    for (int k = 0; k < 3; ++k) ++off[static_cast<size_t>(s.F(t, k)) + 1];
  for (Eigen::Index v = 0; v < nv; ++v) off[static_cast<size_t>(v) + 1] += off[static_cast<size_t>(v)];
  {
    std::vector<index_t> fill(off.begin(), off.end() - 1);
    for (Eigen::Index t = 0; t < nf; ++t)
      for (int k = 0; k < 3; ++k)
        inc[static_cast<size_t>(fill[static_cast<size_t>(s.F(t, k))]++)] = static_cast<index_t>(t);
  }
  PrincipalCurvatures k;
  k.k1 = Eigen::VectorXd::Zero(nv);
  k.k2 = Eigen::VectorXd::Zero(nv);
#pragma omp parallel for schedule(static)
  for (Eigen::Index i = 0; i < nv; ++i) {
    const Eigen::Vector3d ni = N.row(i);
    if (!(ni.squaredNorm() > 0)) continue;
    Eigen::Vector3d t1, t2;
    tangent_frame(ni, t1, t2);
    double kuu = 0, kuv = 0, kvv = 0, wsum = 0;
    for (index_t q = off[static_cast<size_t>(i)]; q < off[static_cast<size_t>(i) + 1]; ++q) {
      const index_t t = inc[static_cast<size_t>(q)];
      const FaceTensor& T = ft[static_cast<size_t>(t)];
      if (!T.ok) continue;
      int corner = 0;
      while (s.F(t, corner) != i) ++corner;
      const double w = wc(t, corner);
      if (!(w > 0)) continue;
      // Rotate the vertex frame onto the face plane (the rotation taking ni to the face normal
      // about their common perpendicular; Rusinkiewicz's rot_coord_sys), then read II there.
      Eigen::Vector3d a1 = t1, a2 = t2;
      const double ndot = ni.dot(T.w);
      if (ndot <= -1.0) {
        a1 = -t1;
        a2 = -t2;
      } else {
        const Eigen::Vector3d perp = T.w - ndot * ni, dperp = (ni + T.w) / (1.0 + ndot);
        a1 -= dperp * perp.dot(t1);
        a2 -= dperp * perp.dot(t2);
      }
      const Eigen::Vector2d c1(a1.dot(T.u), a1.dot(T.v)), c2(a2.dot(T.u), a2.dot(T.v));
      Eigen::Matrix2d II;
      II << T.e, T.f, T.f, T.g;
      kuu += w * c1.dot(II * c1);
      kuv += w * c1.dot(II * c2);
      kvv += w * c2.dot(II * c2);
      wsum += w;
    }
    if (!(wsum > 0)) continue;
    kuu /= wsum;
    kuv /= wsum;
    kvv /= wsum;
    const double h = 0.5 * (kuu + kvv), d = std::hypot(0.5 * (kuu - kvv), kuv);
    k.k1[i] = h + d;
    k.k2[i] = h - d;
  }
  return k;
}

Eigen::VectorXd shape_index(const PrincipalCurvatures& k) {
  Eigen::VectorXd si(k.k1.size());
  for (Eigen::Index i = 0; i < si.size(); ++i)
    si[i] = (2.0 / std::numbers::pi) * std::atan2(k.k1[i] + k.k2[i], k.k1[i] - k.k2[i]);
  return si;
}

Eigen::VectorXd curvedness(const PrincipalCurvatures& k) {
  return ((k.k1.array().square() + k.k2.array().square()) / 2.0).sqrt().matrix();
}

Eigen::VectorXd sulcal_depth(const SurfaceMesh& s) { return sulcal_depth(s, convex_hull(s.V)); }

Eigen::VectorXd sulcal_depth(const SurfaceMesh& s, const ConvexHull& hull) {
  const Eigen::Index nh = hull.F.rows(), nv = s.V.rows();
  // Facet planes (outward unit normal n, offset d = n . corner) and each facet's radius r about
  // its centroid (largest centroid-corner distance).
  MatX3r n(nh, 3);
  Eigen::VectorXd d(nh), r(nh);
  std::vector<double> radii;
  for (Eigen::Index f = 0; f < nh; ++f) {
    const Eigen::Vector3d a = s.V.row(hull.F(f, 0)), b = s.V.row(hull.F(f, 1)), c = s.V.row(hull.F(f, 2));
    const Eigen::Vector3d fn = (b - a).cross(c - a);
    const double len = fn.norm();
    const Eigen::Vector3d g = (a + b + c) / 3.0;
    r[f] = std::max({(a - g).norm(), (b - g).norm(), (c - g).norm()});
    if (len > 0) {
      n.row(f) = (fn / len).transpose();
      d[f] = n.row(f).dot(a);
      radii.push_back(r[f]);
    } else {
      r[f] = -1;  // no plane: its points lie on the neighbouring facets, which are sampled
    }
  }
  if (radii.empty())
    throw DataError("degenerate-points", (s.source.empty() ? std::string("surface") : s.source) +
                                             ": the convex hull has no facet of positive area");
  // Samples: the centroids of the n x n subdivision of each facet (n = ceil(r / rho), at most
  // 64), so every point of a facet lies within rho_eff of one of its samples. Any rho gives the
  // same depths off the hull (the search below always reaches the nearest facet; the value is
  // the same plane distance) up to ties within rounding between facets of one plane; rho only
  // trades the tree's size against the hits per search. 4 x the median
  // facet radius, measured on a 164k-vertex brain-like surface (1 thread, bench_analysis
  // --levels 7): 1 x: 6.2 M samples, 241 hits, 3.0 s; 4 x: 0.44 M, 120 hits, 0.8 s; 16 x: 63 k,
  // 188 hits, 1.0 s; 64 x: 1 229 hits, 2.0 s.
  std::nth_element(radii.begin(), radii.begin() + static_cast<std::ptrdiff_t>(radii.size() / 2), radii.end());
  const double rho = 4.0 * radii[radii.size() / 2];
  std::vector<std::uint32_t> owner;
  std::vector<double> pts;
  double rho_eff = 0;
  for (Eigen::Index f = 0; f < nh; ++f) {
    if (r[f] < 0) continue;
    const int m = static_cast<int>(std::clamp(std::ceil(r[f] / rho), 1.0, 64.0));
    rho_eff = std::max(rho_eff, r[f] / m);
    const Eigen::Vector3d a = s.V.row(hull.F(f, 0)), b = s.V.row(hull.F(f, 1)), c = s.V.row(hull.F(f, 2));
    auto add = [&](double i, double j) {
      const Eigen::Vector3d p = a + (i / m) * (b - a) + (j / m) * (c - a);
      pts.insert(pts.end(), {p.x(), p.y(), p.z()});
      owner.push_back(static_cast<std::uint32_t>(f));
    };
    for (int i = 0; i < m; ++i)
      for (int j = 0; i + j < m; ++j) {
        add(i + 1.0 / 3.0, j + 1.0 / 3.0);                      // upward sub-triangle
        if (i + j + 2 <= m) add(i + 2.0 / 3.0, j + 2.0 / 3.0);  // downward sub-triangle
      }
  }
  const MatX3r P = Eigen::Map<const MatX3r>(pts.data(), static_cast<Eigen::Index>(owner.size()), 3);
  RowCloud cloud{&P};
  RowKdTree<std::uint32_t> tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  Eigen::VectorXd depth(nv);
  // Hull vertices lie on the boundary: depth 0 by definition. Searching would give the smallest
  // of the rounded plane distances (+-1e-16) of the facets it reaches through the vertex (with
  // Qhull's triangulated coplanar facets, also facets not incident to it), and which ones it
  // reaches depends on rho.
  std::vector<char> on_hull(static_cast<size_t>(nv), 0);
  for (Eigen::Index f = 0; f < nh; ++f)
    for (int k = 0; k < 3; ++k) on_hull[static_cast<size_t>(hull.F(f, k))] = 1;
  auto plane = [&](std::uint32_t f, const Eigen::Vector3d& x) { return d[f] - n.row(f).dot(x); };
  // For x inside the hull, every facet's plane distance is >= the distance to the hull
  // boundary, with equality for the facet holding the nearest boundary point p; that facet has a
  // sample within |x - p| + rho_eff <= D + rho_eff of x, D any plane distance.
#pragma omp parallel
  {
    std::vector<std::pair<std::uint32_t, double>> hits;
#pragma omp for schedule(dynamic, 256)
    for (Eigen::Index i = 0; i < nv; ++i) {
      if (on_hull[static_cast<size_t>(i)]) {
        depth[i] = 0;
        continue;
      }
      const Eigen::Vector3d x = s.V.row(i).transpose();
      std::uint32_t idx = 0;
      double d2 = 0;
      tree.knnSearch(x.data(), 1, &idx, &d2);
      double best = plane(owner[idx], x);
      const double rad = std::max(best, 0.0) + rho_eff;
      hits.clear();
      tree.radiusSearch(x.data(), rad * rad * (1 + 1e-12), hits, nanoflann::SearchParams(32, 0, false));
      for (const auto& h : hits) best = std::min(best, plane(owner[h.first], x));
      depth[i] = std::max(best, 0.0);
    }
  }
  return depth;
}

namespace {
// The vertex-independent factors of the Legendre recurrence for l = 0..l_max (index l (l_max + 1) + m,
// m <= l): computed once per call of fold_wavelength instead of once per vertex, where their
// square roots and divisions were most of its cost (3.6 of 3.7 s on a 164k-vertex surface). Each
// entry is the same expression as before, so the harmonics keep their bits.
struct LegendreRecurrence {
  int l_max = 0;
  std::vector<double> a, b;  // Pbar_lm = a_lm (z Pbar_{l-1,m} - b_lm Pbar_{l-2,m}), l >= m + 2
  std::vector<double> diag;  // Pbar_mm = diag_m st Pbar_{m-1,m-1}, m >= 1
  std::vector<double> next;  // Pbar_{m+1,m} = next_m z Pbar_mm
  explicit LegendreRecurrence(int L)
      : l_max(L),
        a(static_cast<size_t>((L + 1) * (L + 1))),
        b(a.size()),
        diag(static_cast<size_t>(L + 1)),
        next(diag.size()) {
    for (int m = 0; m <= L; ++m) {
      if (m > 0) diag[static_cast<size_t>(m)] = std::sqrt((2.0 * m + 1.0) / (2.0 * m));
      next[static_cast<size_t>(m)] = std::sqrt(2.0 * m + 3.0);
      for (int l = m + 2; l <= L; ++l) {
        const double ll = static_cast<double>(l) * l, mm = static_cast<double>(m) * m;
        const auto k = static_cast<size_t>(l * (L + 1) + m);
        a[k] = std::sqrt((4.0 * ll - 1.0) / (ll - mm));
        b[k] = std::sqrt(((l - 1.0) * (l - 1.0) - mm) / (4.0 * (l - 1.0) * (l - 1.0) - 1.0));
      }
    }
  }
};

// The harmonics of kLanes points at once: out[k * kLanes + q] is harmonic k at point q. Each
// lane does the same operations in the same order (no FMA contraction in the host code), so a
// value does not depend on its lane or on the other points, and equals what the one-point
// loop of the earlier code gave (bench_analysis --hash); the lanes only let the compiler use
// vector registers for the recurrence (1.9 -> 0.85 s for the wavelength of a 164k-vertex
// surface at 1 thread).
constexpr int kLanes = 4;
void real_spherical_harmonics_for_lanes(const Eigen::Vector3d* p, const LegendreRecurrence& rec, double* out) {
  const int l_max = rec.l_max;
  double z[kLanes], st[kLanes], c1[kLanes], s1[kLanes], cm[kLanes], sm[kLanes], pmm[kLanes];
  for (int q = 0; q < kLanes; ++q) {
    const double len = p[q].norm();
    z[q] = len > 0 ? std::clamp(p[q].z() / len, -1.0, 1.0) : 1.0;
    st[q] = len > 0 ? std::hypot(p[q].x(), p[q].y()) / len : 0.0;
    const double phi = std::atan2(p[q].y(), p[q].x());
    c1[q] = std::cos(phi);
    s1[q] = std::sin(phi);
    cm[q] = 1;
    sm[q] = 0;
    pmm[q] = 1.0 / std::sqrt(4.0 * std::numbers::pi);
  }
  for (int m = 0; m <= l_max; ++m) {
    if (m > 0) {
      const double dg = rec.diag[static_cast<size_t>(m)];
      for (int q = 0; q < kLanes; ++q) {
        pmm[q] *= dg * st[q];
        const double c = cm[q] * c1[q] - sm[q] * s1[q];
        sm[q] = sm[q] * c1[q] + cm[q] * s1[q];
        cm[q] = c;
      }
    }
    double p2[kLanes], p1[kLanes], pl[kLanes];
    for (int q = 0; q < kLanes; ++q) {
      p2[q] = 0;
      p1[q] = pmm[q];
    }
    for (int l = m; l <= l_max; ++l) {
      if (l == m) {
        for (int q = 0; q < kLanes; ++q) pl[q] = pmm[q];
      } else if (l == m + 1) {
        const double nx = rec.next[static_cast<size_t>(m)];
        for (int q = 0; q < kLanes; ++q) pl[q] = nx * z[q] * pmm[q];
      } else {
        const auto k = static_cast<size_t>(l * (l_max + 1) + m);
        const double a = rec.a[k], b = rec.b[k];
        for (int q = 0; q < kLanes; ++q) pl[q] = a * (z[q] * p1[q] - b * p2[q]);
      }
      if (l > m)
        for (int q = 0; q < kLanes; ++q) {
          p2[q] = p1[q];
          p1[q] = pl[q];
        }
      const int base = l * l + l;
      if (m == 0) {
        for (int q = 0; q < kLanes; ++q) out[base * kLanes + q] = pl[q];
      } else {
        for (int q = 0; q < kLanes; ++q) {
          out[(base + m) * kLanes + q] = std::numbers::sqrt2 * pl[q] * cm[q];
          out[(base - m) * kLanes + q] = std::numbers::sqrt2 * pl[q] * sm[q];
        }
      }
    }
  }
}
}  // namespace

void real_spherical_harmonics(const Eigen::Vector3d& p, int l_max, double* out) {
  // The point in lane 0, the pole in the others.
  Eigen::Vector3d pts[kLanes];
  for (int q = 0; q < kLanes; ++q) pts[q] = q == 0 ? p : Eigen::Vector3d::UnitZ();
  const int nc = (l_max + 1) * (l_max + 1);
  std::vector<double> y(static_cast<size_t>(nc) * kLanes);
  real_spherical_harmonics_for_lanes(pts, LegendreRecurrence(l_max), y.data());
  for (int k = 0; k < nc; ++k) out[k] = y[static_cast<size_t>(k) * kLanes];
}

FoldWavelength fold_wavelength(const MatX3r& S, const MatX3i& F, const Eigen::VectorXd& H, double area,
                               const WavelengthOptions& opt) {
  if (opt.l_min < 1 || opt.l_max < opt.l_min)
    throw UsageError("fold wavelength: the degree range l_min = " + std::to_string(opt.l_min) +
                     ", l_max = " + std::to_string(opt.l_max) + " must satisfy 1 <= l_min <= l_max");
  FoldWavelength w;
  w.l_min = opt.l_min;
  w.radius = std::sqrt(area / (4.0 * std::numbers::pi));
  w.wavelength = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Index nv = H.size();
  w.l_max = std::min(opt.l_max, static_cast<int>(std::floor(std::sqrt(static_cast<double>(nv) / 4.0))));
  w.power = Eigen::VectorXd::Zero(w.l_max + 1);
  if (S.rows() == 0) {
    w.status = "NO-MAP";
    return w;
  }
  if (S.rows() != nv)
    throw UsageError("fold wavelength: " + std::to_string(S.rows()) + " map rows for " + std::to_string(nv) +
                     " values");
  if (w.l_max < w.l_min) {
    w.status = "COARSE";
    return w;
  }
  // Lumped spherical areas: a third of each face's solid angle (Van Oosterom & Strackee) per corner.
  Eigen::VectorXd wt = Eigen::VectorXd::Zero(nv);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = S.row(F(f, 0)), b = S.row(F(f, 1)), c = S.row(F(f, 2));
    const double om = std::abs(2.0 * std::atan2(a.dot(b.cross(c)), 1.0 + a.dot(b) + b.dot(c) + c.dot(a)));
    for (int k = 0; k < 3; ++k) wt[F(f, k)] += om / 3.0;
  }
  double wsum = 0, hsum = 0;
  for (Eigen::Index i = 0; i < nv; ++i) {
    wsum += wt[i];
    hsum += wt[i] * H[i];
  }
  const double hbar = wsum > 0 ? hsum / wsum : 0.0;
  const int L = w.l_max, nc = (L + 1) * (L + 1);
  // Fixed blocks of vertices summed in parallel, then the block sums in block order: the same
  // bits for any thread count.
  constexpr Eigen::Index kBlocks = 64;
  const Eigen::Index chunk = (nv + kBlocks - 1) / kBlocks;
  Eigen::MatrixXd part = Eigen::MatrixXd::Zero(nc, kBlocks);
  const LegendreRecurrence rec(L);
#pragma omp parallel
  {
    // Vertices with g != 0 in block order, kLanes at a time; part(k, blk) gets the lanes' terms
    // in vertex order, as a loop over single vertices would add them. A short last group is
    // padded with g = 0 at the pole, whose terms (+-0) leave every sum's bits unchanged.
    std::vector<double> y(static_cast<size_t>(nc) * kLanes);
    Eigen::Vector3d pts[kLanes];
    double gs[kLanes];
#pragma omp for schedule(dynamic, 1)
    for (Eigen::Index blk = 0; blk < kBlocks; ++blk) {
      const Eigen::Index b = blk * chunk, e = std::min(nv, b + chunk);
      int filled = 0;
      auto flush = [&]() {
        for (int q = filled; q < kLanes; ++q) {
          pts[q] = Eigen::Vector3d::UnitZ();
          gs[q] = 0;
        }
        real_spherical_harmonics_for_lanes(pts, rec, y.data());
        for (int k = 0; k < nc; ++k) {
          double acc = part(k, blk);
          for (int q = 0; q < kLanes; ++q) acc += gs[q] * y[static_cast<size_t>(k) * kLanes + static_cast<size_t>(q)];
          part(k, blk) = acc;
        }
        filled = 0;
      };
      for (Eigen::Index i = b; i < e; ++i) {
        const double g = wt[i] * (H[i] - hbar);
        if (g == 0) continue;
        pts[filled] = S.row(i).transpose();
        gs[filled] = g;
        if (++filled == kLanes) flush();
      }
      if (filled > 0) flush();
    }
  }
  Eigen::VectorXd c = Eigen::VectorXd::Zero(nc);
  for (Eigen::Index blk = 0; blk < kBlocks; ++blk) c += part.col(blk);
  w.power = Eigen::VectorXd::Zero(L + 1);
  for (int l = 1; l <= L; ++l)
    for (int m = -l; m <= l; ++m) w.power[l] += c[l * l + l + m] * c[l * l + l + m];
  double best = 0, band = 0;
  for (int l = w.l_min; l <= L; ++l) {
    band += w.power[l];
    if (w.power[l] > best) {
      best = w.power[l];
      w.degree = l;
    }
  }
  w.band_rms = std::sqrt(band / (4.0 * std::numbers::pi));
  // Exactly constant H, or a band power at rounding level of the mean's (e.g. a plane).
  if (!(best > 1e-28 * (hbar * hbar * 4.0 * std::numbers::pi))) {
    w.degree = 0;
    w.status = "FLAT";
    return w;
  }
  w.wavelength = 2.0 * std::numbers::pi * w.radius / std::sqrt(static_cast<double>(w.degree) * (w.degree + 1));
  w.status = "OK";
  return w;
}

}  // namespace cf::analysis
