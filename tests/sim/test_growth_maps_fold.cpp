// Validation of regional growth (issue 17 item 2): on a small default-like ellipsoid, an
// alpha map of 2 on the x > 0 half and 1 on the other folds the x > 0 half more.
//
// Per half (surface vertices by their REST position x > 0 or x < 0; a triangle belongs to the
// half of its rest centroid):
//   GI_half   = area of the half's surface triangles / area of the half's triangles of the
//               convex hull of the whole current surface (hull triangles index surface
//               vertices, so they are split by the same rest centroids); ~1 for the smooth
//               ellipsoid, > 1 when the half is folded
//   mean |H|  = sum_v ML_v |H_v| / sum_v ML_v over the half's vertices, H the cotangent mean
//               curvature (analysis texture A2), ML the lumped vertex area, in 1/length
//               (normalised units)
// It prints a greppable RESULT line with both per half at t = 0 and at the end.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "host/analysis/convex_hull.hpp"
#include "host/analysis/operators.hpp"
#include "host/analysis/textures.hpp"
#include "host/gen/generate.hpp"
#include "host/io/surface_formats.hpp"
#include "host/mesh/normalize.hpp"
#include "host/mesh/reorder.hpp"
#include "host/sim/simulation.hpp"
#include "testutil.hpp"

namespace cf {
namespace {

struct HalfStats {
  double gi[2] = {0, 0};      // [0]: x > 0, [1]: x < 0
  double mean_H[2] = {0, 0};  // area-weighted mean |H|
};

double tri_area(const MatX3r& V, index_t a, index_t b, index_t c) {
  const Eigen::Vector3d pa = V.row(a).transpose(), pb = V.row(b).transpose(), pc = V.row(c).transpose();
  return 0.5 * (pb - pa).cross(pc - pa).norm();
}

HalfStats half_stats(const SurfaceMesh& s, const MatX3r& rest) {
  HalfStats h;
  auto side = [&](index_t a, index_t b, index_t c) { return rest(a, 0) + rest(b, 0) + rest(c, 0) > 0 ? 0 : 1; };
  double area[2] = {0, 0}, hull[2] = {0, 0};
  for (index_t f = 0; f < s.num_faces(); ++f)
    area[side(s.F(f, 0), s.F(f, 1), s.F(f, 2))] += tri_area(s.V, s.F(f, 0), s.F(f, 1), s.F(f, 2));
  const analysis::ConvexHull ch = analysis::convex_hull(s.V);
  for (Eigen::Index f = 0; f < ch.F.rows(); ++f)
    hull[side(ch.F(f, 0), ch.F(f, 1), ch.F(f, 2))] += tri_area(s.V, ch.F(f, 0), ch.F(f, 1), ch.F(f, 2));
  const analysis::SurfaceOperators op = analysis::assemble_operators(s);
  const Eigen::VectorXd H = analysis::mean_curvature_cotangent(s, op, analysis::vertex_normals_area_weighted(s));
  double hw[2] = {0, 0}, w[2] = {0, 0};
  for (index_t v = 0; v < s.num_vertices(); ++v) {
    const int k = rest(v, 0) > 0 ? 0 : 1;
    hw[k] += op.ML(v) * std::abs(H(v));
    w[k] += op.ML(v);
  }
  for (int k = 0; k < 2; ++k) {
    h.gi[k] = area[k] / hull[k];
    h.mean_H[k] = hw[k] / w[k];
  }
  return h;
}

TEST(GrowthMapsFold, DoubledAlphaOnOneHalfFoldsThatHalfMore) {
  const auto t0 = std::chrono::steady_clock::now();
  // the study's default ellipsoid (semi-axes 1, 0.8, 0.65), graded, at a coarser surface size
  EllipsoidSpec spec;
  spec.a = 1.0;
  spec.b = 0.8;
  spec.c = 0.65;
  spec.h = 0.06;
  spec.h_core = 0.18;
  spec.fine_depth = 0.18;
  spec.grade_width = 0.2;
  spec.algorithm3d = 1;  // Delaunay: deterministic
  TetMesh mesh = generate_ellipsoid(spec);
  normalize_mesh(mesh);
  reorder_for_locality(mesh);
  const TetSurface surf = extract_surface(mesh);
  // the map in "result" order (the surface order of this run): 2 on x > 0, 1 on x < 0
  std::vector<double> v(surf.surf_to_node.size());
  for (size_t s = 0; s < v.size(); ++s) v[s] = surf.surface.V(static_cast<Eigen::Index>(s), 0) > 0 ? 2.0 : 1.0;
  const std::string map = (test::scratch_dir("growth_maps_fold") / "alpha_half.func.gii").string();
  write_gifti_textures({SurfaceTexture{"alpha", v}}, map);
  SimConfig cfg;
  cfg.solver.growth.H0 = 0.08;  // resolved by the coarser mesh (>= 1.5 a)
  cfg.maps.alpha.path = map;
  cfg.maps.order = MapVertexOrder::Result;
  cfg.maps.smoothing_radius = 0.06;
  Simulation sim(mesh, surf, cfg);
  const MatX3r rest = surf.surface.V;
  const HalfStats s0 = half_stats(sim.current_surface(), rest);
  const double t_end = 0.35;
  while (sim.time() < t_end) sim.step(50);
  const HalfStats s1 = half_stats(sim.current_surface(), rest);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "RESULT growth_map_half nodes=%d tets=%d a=%.4g steps=%lld t=%.4g GI0(x>0)=%.4f GI0(x<0)=%.4f "
      "GI(x>0)=%.4f GI(x<0)=%.4f meanH0(x>0)=%.4f meanH0(x<0)=%.4f meanH(x>0)=%.4f meanH(x<0)=%.4f wall_s=%.1f "
      "isa=%s\n",
      mesh.num_nodes(), mesh.num_tets(), sim.setup_info().a, static_cast<long long>(sim.step_count()), sim.time(),
      s0.gi[0], s0.gi[1], s1.gi[0], s1.gi[1], s0.mean_H[0], s0.mean_H[1], s1.mean_H[0], s1.mean_H[1], wall,
      sim.solver().kernel_isa());
  EXPECT_LT(std::abs(s0.gi[0] - s0.gi[1]), 0.02);  // the halves start alike
  EXPECT_GT(s1.gi[0], s1.gi[1] + 0.02);
  EXPECT_GT(s1.mean_H[0], s1.mean_H[1]);
}

}  // namespace
}  // namespace cf
