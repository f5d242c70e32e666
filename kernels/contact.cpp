#include "kernels/contact.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <nanoflann.hpp>

namespace cf {

TriangleClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Ericson 5.1.5 ClosestPtPointTriangle; each Voronoi region returns its barycentrics.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const real_t d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {a, 1, 0, 0};  // vertex region A
  const Vec3 bp = p - b;
  const real_t d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {b, 0, 1, 0};  // vertex region B
  const real_t vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {  // edge AB
    const real_t v = d1 / (d1 - d3);
    return {a + v * ab, 1 - v, v, 0};
  }
  const Vec3 cp = p - c;
  const real_t d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {c, 0, 0, 1};  // vertex region C
  const real_t vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {  // edge AC
    const real_t w = d2 / (d2 - d6);
    return {a + w * ac, 1 - w, 0, w};
  }
  const real_t va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {  // edge BC
    const real_t w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), 0, 1 - w, w};
  }
  const real_t denom = 1 / (va + vb + vc);  // interior
  const real_t v = vb * denom, w = vc * denom;
  return {a + ab * v + ac * w, 1 - v - w, v, w};
}

namespace {

inline Vec3 node_pos(const real_t* x, index_t n) {
  return Vec3(x[3 * static_cast<size_t>(n)], x[3 * static_cast<size_t>(n) + 1], x[3 * static_cast<size_t>(n) + 2]);
}

// nanoflann dataset adaptor over face centroids (#F x 3 row-major).
struct CentroidCloud {
  const std::vector<real_t>* pts;
  size_t kdtree_get_point_count() const { return pts->size() / 3; }
  real_t kdtree_get_pt(size_t i, size_t d) const { return (*pts)[3 * i + d]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};
using CentroidTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<real_t, CentroidCloud>, CentroidCloud, 3, index_t>;

// Candidate faces within `radius` (closest-point distance) of every surface vertex, excluding
// faces containing the vertex and those for which skip(s, face) is true. Lists sorted.
template <class Skip>
void faces_within_for_surf_verts(const std::vector<index_t>& surf_to_node, const std::vector<index_t>& faces,
                                 const real_t* x, real_t radius, Skip skip, index_t parallel_min,
                                 std::vector<index_t>& begin, std::vector<index_t>& out) {
  const index_t ns = static_cast<index_t>(surf_to_node.size());
  const index_t nf = static_cast<index_t>(faces.size() / 3);
  std::vector<real_t> cent(3 * static_cast<size_t>(nf));
  real_t rmax = 0;
  for (index_t f = 0; f < nf; ++f) {
    const Vec3 a = node_pos(x, surf_to_node[static_cast<size_t>(faces[3 * f])]);
    const Vec3 b = node_pos(x, surf_to_node[static_cast<size_t>(faces[3 * f + 1])]);
    const Vec3 c = node_pos(x, surf_to_node[static_cast<size_t>(faces[3 * f + 2])]);
    const Vec3 m = (a + b + c) / 3.0;
    for (int d = 0; d < 3; ++d) cent[3 * static_cast<size_t>(f) + d] = m(d);
    rmax = std::max({rmax, (a - m).norm(), (b - m).norm(), (c - m).norm()});
  }
  std::vector<std::vector<index_t>> lists(static_cast<size_t>(ns));
  if (nf > 0) {
    CentroidCloud cloud{&cent};
    CentroidTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    tree.buildIndex();
    const real_t R = radius + rmax;
#pragma omp parallel if (ns > parallel_min)
    {
      std::vector<std::pair<index_t, real_t>> found;
#pragma omp for schedule(dynamic, 64)
      for (index_t s = 0; s < ns; ++s) {
        const Vec3 p = node_pos(x, surf_to_node[static_cast<size_t>(s)]);
        found.clear();
        tree.radiusSearch(p.data(), R * R, found, nanoflann::SearchParams(32, 0, false));
        auto& L = lists[static_cast<size_t>(s)];
        for (const auto& [f, d2] : found) {
          (void)d2;
          const index_t* fv = &faces[3 * static_cast<size_t>(f)];
          if (fv[0] == s || fv[1] == s || fv[2] == s) continue;
          if (skip(s, f)) continue;
          const auto cp = closest_point_on_triangle(p, node_pos(x, surf_to_node[static_cast<size_t>(fv[0])]),
                                                    node_pos(x, surf_to_node[static_cast<size_t>(fv[1])]),
                                                    node_pos(x, surf_to_node[static_cast<size_t>(fv[2])]));
          if ((cp.q - p).norm() < radius) L.push_back(f);
        }
        std::sort(L.begin(), L.end());
      }
    }
  }
  begin.assign(static_cast<size_t>(ns) + 1, 0);
  for (index_t s = 0; s < ns; ++s)
    begin[static_cast<size_t>(s) + 1] =
        begin[static_cast<size_t>(s)] + static_cast<index_t>(lists[static_cast<size_t>(s)].size());
  out.resize(static_cast<size_t>(begin.back()));
  for (index_t s = 0; s < ns; ++s)
    std::copy(lists[static_cast<size_t>(s)].begin(), lists[static_cast<size_t>(s)].end(),
              out.begin() + begin[static_cast<size_t>(s)]);
}

}  // namespace

void ContactState::init(std::vector<index_t> surf_to_node, std::vector<index_t> faces, const real_t* x0, real_t a,
                        const ContactParams& p) {
  params_ = p;
  a_ = a;
  hs_ = p.hs_factor * a;
  hc_ = p.hc_factor * a;
  surf_to_node_ = std::move(surf_to_node);
  faces_ = std::move(faces);
  const index_t ns = num_surf_verts();
  side_.assign(static_cast<size_t>(ns), 1);
  for (index_t s = 0; s < ns; ++s)
    side_[static_cast<size_t>(s)] = node_pos(x0, surf_to_node_[static_cast<size_t>(s)])(1) >= p.y_mid ? 1 : -1;
  self_f_.assign(3 * static_cast<size_t>(ns), 0.0);
  excl_begin_.assign(static_cast<size_t>(ns) + 1, 0);
  excl_face_.clear();
  if (p.exclude_rest_pairs && ns > 0) {
    // 1-ring neighbours of every surface vertex (from the faces), sorted.
    std::vector<std::vector<index_t>> ring(static_cast<size_t>(ns));
    for (size_t f = 0; f < faces_.size() / 3; ++f)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (i != j) ring[static_cast<size_t>(faces_[3 * f + i])].push_back(faces_[3 * f + j]);
    for (auto& r : ring) {
      std::sort(r.begin(), r.end());
      r.erase(std::unique(r.begin(), r.end()), r.end());
    }
    // Excluded: within hc at rest AND the face contains a 1-ring neighbour of s.
    std::vector<index_t> cand_begin, cand;
    faces_within_for_surf_verts(
        surf_to_node_, faces_, x0, hc_, [](index_t, index_t) { return false; }, params_.parallel_min_surf_verts,
        cand_begin, cand);
    std::vector<index_t> keep;
    for (index_t s = 0; s < ns; ++s) {
      const auto& r = ring[static_cast<size_t>(s)];
      for (index_t k = cand_begin[static_cast<size_t>(s)]; k < cand_begin[static_cast<size_t>(s) + 1]; ++k) {
        const index_t f = cand[static_cast<size_t>(k)];
        bool close = false;
        for (int i = 0; i < 3; ++i)
          close |= std::binary_search(r.begin(), r.end(), faces_[3 * static_cast<size_t>(f) + i]);
        if (close) excl_face_.push_back(f);
      }
      excl_begin_[static_cast<size_t>(s) + 1] = static_cast<index_t>(excl_face_.size());
    }
  }
  rebuilds_ = 0;
  if (enabled()) rebuild_for_surf_verts(x0);
}

bool ContactState::is_excluded(index_t s, index_t face) const {
  auto b = excl_face_.begin() + excl_begin_[static_cast<size_t>(s)];
  auto e = excl_face_.begin() + excl_begin_[static_cast<size_t>(s) + 1];
  return std::binary_search(b, e, face);
}

void ContactState::mark_moved_for_surf_verts(const real_t* x, int* thread_flag) const {
  const real_t lim = 0.5 * (hs_ - hc_);
  const real_t lim2 = lim * lim;
  const index_t ns = num_surf_verts();
  int need = 0;
#pragma omp for schedule(static)
  for (index_t s = 0; s < ns; ++s) {
    const real_t* xp = x + 3 * static_cast<size_t>(surf_to_node_[static_cast<size_t>(s)]);
    const real_t* xr = &x_at_rebuild_[3 * static_cast<size_t>(s)];
    const real_t d0 = xp[0] - xr[0], d1 = xp[1] - xr[1], d2 = xp[2] - xr[2];
    need |= (d0 * d0 + d1 * d1 + d2 * d2 > lim2) ? 1 : 0;
  }
  if (need) *thread_flag = 1;
}

void ContactState::rebuild_for_surf_verts(const real_t* x) {
  faces_within_for_surf_verts(
      surf_to_node_, faces_, x, hs_, [this](index_t s, index_t f) { return is_excluded(s, f); },
      params_.parallel_min_surf_verts, pair_begin_, pair_face_);
  const index_t ns = num_surf_verts();
  const size_t np = pair_face_.size();
  // Transposed list: for every surface vertex, the (pair, corner) slots in which it is a
  // triangle corner, in ascending pair order (fixed, thread-independent).
  tr_begin_.assign(static_cast<size_t>(ns) + 1, 0);
  for (size_t k = 0; k < np; ++k)
    for (int c = 0; c < 3; ++c)
      ++tr_begin_[static_cast<size_t>(faces_[3 * static_cast<size_t>(pair_face_[k]) + c]) + 1];
  for (index_t s = 0; s < ns; ++s) tr_begin_[static_cast<size_t>(s) + 1] += tr_begin_[static_cast<size_t>(s)];
  tr_entry_.resize(static_cast<size_t>(tr_begin_.back()));
  std::vector<index_t> pos(tr_begin_.begin(), tr_begin_.end() - 1);
  for (size_t k = 0; k < np; ++k)
    for (int c = 0; c < 3; ++c) {
      const index_t t = faces_[3 * static_cast<size_t>(pair_face_[k]) + c];
      tr_entry_[static_cast<size_t>(pos[static_cast<size_t>(t)]++)] =
          static_cast<index_t>(3 * k + static_cast<size_t>(c));
    }
  pair_f_.assign(3 * np, 0.0);
  pair_bary_.assign(3 * np, 0.0);
  x_at_rebuild_.resize(3 * static_cast<size_t>(ns));
  for (index_t s = 0; s < ns; ++s)
    for (int d = 0; d < 3; ++d)
      x_at_rebuild_[3 * static_cast<size_t>(s) + d] =
          x[3 * static_cast<size_t>(surf_to_node_[static_cast<size_t>(s)]) + d];
  ++rebuilds_;
}

std::vector<index_t> ContactState::pairs_of(index_t s) const {
  return std::vector<index_t>(pair_face_.begin() + pair_begin_[static_cast<size_t>(s)],
                              pair_face_.begin() + pair_begin_[static_cast<size_t>(s) + 1]);
}

size64_t ContactState::bytes() const {
  auto v = [](const auto& c) { return static_cast<size64_t>(c.size() * sizeof(c[0])); };
  return v(surf_to_node_) + v(faces_) + v(side_) + v(excl_begin_) + v(excl_face_) + v(pair_begin_) + v(pair_face_) +
         v(tr_begin_) + v(tr_entry_) + v(pair_f_) + v(pair_bary_) + v(self_f_) + v(x_at_rebuild_);
}

void ContactState::compute_pair_forces_for_surf_verts(const real_t* x, const real_t* vn0, const real_t* gr, real_t rho,
                                                      real_t K, real_t dt, bool nowait) {
  const index_t ns = num_surf_verts();
  // f = kc a^2 (r - hc)/hc (q - p)/r  is a spring of stiffness kc a^2 / hc [force/length].
  const real_t k_nominal = params_.kc_factor * K * a_ * a_ / hc_;
  const real_t k_mass = 1.0 / (4.0 * dt * dt);  // times m_min
  auto one_vertex = [&](index_t s) {
    const index_t pn = surf_to_node_[static_cast<size_t>(s)];
    const Vec3 p = node_pos(x, pn);
    Vec3 fp = Vec3::Zero();
    const bool gated = params_.gate_by_core && gr[pn] <= 0.0;
    for (index_t k = pair_begin_[static_cast<size_t>(s)]; k < pair_begin_[static_cast<size_t>(s) + 1]; ++k) {
      real_t* pf = &pair_f_[3 * static_cast<size_t>(k)];
      real_t* pb = &pair_bary_[3 * static_cast<size_t>(k)];
      pf[0] = pf[1] = pf[2] = 0.0;
      if (gated) continue;
      const index_t* fv = &faces_[3 * static_cast<size_t>(pair_face_[static_cast<size_t>(k)])];
      const index_t na = surf_to_node_[static_cast<size_t>(fv[0])], nb = surf_to_node_[static_cast<size_t>(fv[1])],
                    nc = surf_to_node_[static_cast<size_t>(fv[2])];
      const Vec3 a = node_pos(x, na), b = node_pos(x, nb), c = node_pos(x, nc);
      const auto cp = closest_point_on_triangle(p, a, b, c);
      const Vec3 d = cp.q - p;
      const real_t r = d.norm();
      if (!(r < hc_) || r <= 0.0) continue;
      const real_t m_min = rho * std::min({vn0[pn], vn0[na], vn0[nb], vn0[nc]});
      const real_t kp = std::min(k_nominal, m_min * k_mass);
      Vec3 F = kp * (r - hc_) * d / r;
      Vec3 n = (b - a).cross(c - a);
      const real_t nn = n.norm();
      if (nn > 0) {
        n /= nn;
        const real_t fn = F.dot(n);
        if (fn < 0) F -= 2.0 * fn * n;
      }
      pf[0] = F(0);
      pf[1] = F(1);
      pf[2] = F(2);
      pb[0] = cp.u;
      pb[1] = cp.v;
      pb[2] = cp.w;
      fp += F;
    }
    real_t* sf = &self_f_[3 * static_cast<size_t>(s)];
    sf[0] = fp(0);
    sf[1] = fp(1);
    sf[2] = fp(2);
  };
  if (nowait) {
#pragma omp for schedule(static) nowait
    for (index_t s = 0; s < ns; ++s) one_vertex(s);
  } else {
#pragma omp for schedule(static)
    for (index_t s = 0; s < ns; ++s) one_vertex(s);
  }
}

void ContactState::add_forces_for_surf_verts(const real_t* x, real_t K, real_t* f) {
  const index_t ns = num_surf_verts();
  const real_t k_mid = K * a_ * a_ / hc_;
#pragma omp for schedule(static)
  for (index_t s = 0; s < ns; ++s) {
    const real_t* sf = &self_f_[3 * static_cast<size_t>(s)];
    real_t f0 = sf[0], f1 = sf[1], f2 = sf[2];
    for (index_t i = tr_begin_[static_cast<size_t>(s)]; i < tr_begin_[static_cast<size_t>(s) + 1]; ++i) {
      const index_t ent = tr_entry_[static_cast<size_t>(i)];
      const size_t k = static_cast<size_t>(ent / 3);
      const real_t w = pair_bary_[3 * k + static_cast<size_t>(ent % 3)];
      f0 -= w * pair_f_[3 * k];
      f1 -= w * pair_f_[3 * k + 1];
      f2 -= w * pair_f_[3 * k + 2];
    }
    const index_t n = surf_to_node_[static_cast<size_t>(s)];
    if (params_.midplane) {
      const real_t y = x[3 * static_cast<size_t>(n) + 1];
      const int side = side_[static_cast<size_t>(s)];
      if ((side > 0 && y < params_.y_mid) || (side < 0 && y > params_.y_mid)) f1 += k_mid * (params_.y_mid - y);
    }
    f[3 * static_cast<size_t>(n)] += f0;
    f[3 * static_cast<size_t>(n) + 1] += f1;
    f[3 * static_cast<size_t>(n) + 2] += f2;
  }
}

}  // namespace cf
