// mesh_surface_interior graded (fine band below the surface, coarse core) against uniform at
// the same surface size; the --cortex-elements and run-cost arithmetic; the dHCP brain.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "host/core/error.hpp"
#include "host/gen/generate.hpp"
#include "host/io/mesh_io.hpp"
#include "host/mesh/normalize.hpp"
#include "host/mesh/quality.hpp"
#include "host/mesh/surface_mesh.hpp"
#include "testutil.hpp"

namespace cf {
namespace {

using Vec3 = Eigen::Vector3d;

// Distance from p to triangle abc (Ericson, Real-Time Collision Detection 5.1.5).
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double den = 1 / (va + vb + vc);
  return (p - (a + ab * (vb * den) + ac * (vc * den))).norm();
}

double distance_to_surface(const Vec3& p, const SurfaceMesh& s) {
  double best = std::numeric_limits<double>::infinity();
  for (index_t f = 0; f < s.num_faces(); ++f)
    best = std::min(best, point_triangle_distance(p, s.V.row(s.F(f, 0)).transpose(), s.V.row(s.F(f, 1)).transpose(),
                                                  s.V.row(s.F(f, 2)).transpose()));
  return best;
}

// Unit sphere's boundary from gmsh at edge 0.1 (Delaunay: deterministic).
SurfaceMesh graded_input_sphere() {
  EllipsoidSpec spec;
  spec.h = 0.1;
  spec.threads = 1;
  spec.algorithm3d = 1;
  SurfaceMesh s = extract_surface(generate_ellipsoid(spec)).surface;
  s.source = "sphere surface";
  return s;
}

// Mean edge length of the tets whose centroid is at depth (1 - |centroid|, unit sphere) in [lo, hi).
double mean_edge_at_depth(const TetMesh& m, double lo, double hi, index_t* count) {
  double sum = 0;
  index_t n = 0;
  for (index_t e = 0; e < m.num_tets(); ++e) {
    Vec3 c = Vec3::Zero();
    for (int k = 0; k < 4; ++k) c += m.nodes.row(m.tets(e, k)).transpose();
    const double depth = 1 - (c / 4).norm();
    if (depth < lo || depth >= hi) continue;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) sum += (m.nodes.row(m.tets(e, i)) - m.nodes.row(m.tets(e, j))).norm();
    ++n;
  }
  *count = n;
  return n ? sum / (6.0 * static_cast<double>(n)) : 0.0;
}

TEST(GradedSurfaceMesh, FewerTetsThanUniformWithAFineBandOnTheInputSurface) {
  const SurfaceMesh in = graded_input_sphere();
  SurfaceMeshingOptions uni;
  uni.h = 0.07;
  uni.threads = 1;
  SurfaceMeshingOptions gr = uni;
  gr.h_core = 0.28;
  gr.fine_depth = 0.1;
  gr.grade_width = 0.25;
  const TetMesh mu = mesh_surface_interior(in, uni);
  const TetMesh mg = mesh_surface_interior(in, gr);
  const TetSurface su = extract_surface(mu), sg = extract_surface(mg);
  // Fewer tets (measured 2.4 x fewer at h 0.06, band 0.12 + 0.3: on a unit ball the band is
  // most of the volume); the surface is meshed at the same size.
  EXPECT_LT(2.0 * static_cast<double>(mg.num_tets()), static_cast<double>(mu.num_tets()))
      << mg.num_tets() << " graded vs " << mu.num_tets() << " uniform";
  const double ratio = static_cast<double>(sg.surface.num_vertices()) / su.surface.num_vertices();
  EXPECT_GT(ratio, 0.8);
  EXPECT_LT(ratio, 1.25);
  EXPECT_NEAR(mean_edge_length(sg.surface), gr.h, 0.15 * gr.h);
  // Surface nodes lie on the input triangles (gmsh reparametrises the input's own facets).
  double worst = 0;
  for (index_t v = 0; v < sg.surface.num_vertices(); v += 3)
    worst = std::max(worst, distance_to_surface(sg.surface.V.row(v).transpose(), in));
  EXPECT_LT(worst, 1e-6);
  // Enclosed volume within 1 % of the input surface's.
  EXPECT_NEAR(total_tet_volume(mg), enclosed_volume(in), 0.01 * enclosed_volume(in));
  EXPECT_EQ(compute_mesh_quality(mg).num_inverted, 0);
  // The fine band and the coarse core. HXT's interior tets are ~1.4 x the target edge
  // (generate.hpp), in both the band and the core: compare with the uniform mesh's band.
  index_t nb = 0, nc = 0, nu = 0;
  const double band = mean_edge_at_depth(mg, 0.0, gr.fine_depth, &nb);
  const double core = mean_edge_at_depth(mg, gr.fine_depth + gr.grade_width, 2.0, &nc);
  const double band_uniform = mean_edge_at_depth(mu, 0.0, gr.fine_depth, &nu);
  ASSERT_GT(nb, 100);
  ASSERT_GT(nc, 20);
  EXPECT_NEAR(band, band_uniform, 0.15 * band_uniform) << "band edges as in the uniform mesh";
  EXPECT_GT(band, 0.8 * gr.h);
  EXPECT_LT(band, 1.6 * gr.h);
  EXPECT_GT(core / band, 0.6 * gr.h_core / gr.h) << "core " << core << " band " << band;
  EXPECT_LT(core / band, 1.4 * gr.h_core / gr.h) << "core " << core << " band " << band;
}

TEST(GradedSurfaceMesh, EstimateFollowsTheGrading) {
  const double V = 4.0 / 3.0 * std::numbers::pi, A = 4 * std::numbers::pi;
  SurfaceMeshingOptions o;
  o.h = 0.05;
  const MeshSizeEstimate u = estimate_surface_mesh(V, A, o);
  EXPECT_DOUBLE_EQ(u.tets, estimate_surface_mesh(V, A, 0.05).tets);
  o.h_core = 0.2;
  o.fine_depth = 0.1;
  o.grade_width = 0.2;
  const MeshSizeEstimate g = estimate_surface_mesh(V, A, o);
  // Sphere: the band [0, 0.1) holds V (1 - 0.9^3) at weight 1, the core below 0.3 deep
  // V 0.7^3 at (1/4)^3; the ramp lies in between.
  const double lo = V * (1 - std::pow(0.9, 3)) + V * std::pow(0.7, 3) / 64;
  const double hi = lo + V * (std::pow(0.9, 3) - std::pow(0.7, 3));
  EXPECT_GT(g.effective_volume, lo);
  EXPECT_LT(g.effective_volume, hi);
}

TEST(GradedSurfaceMesh, BadOptionsAreUsageErrorsNamingTheField) {
  const SurfaceMesh in = graded_input_sphere();
  const auto msg = [&](SurfaceMeshingOptions o) {
    try {
      mesh_surface_interior(in, o);
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("no UsageError");
  };
  SurfaceMeshingOptions o;
  o.h = 0.1;
  o.h_core = 0.3;
  o.grade_width = 0.2;
  o.fine_depth = -1;
  EXPECT_NE(msg(o).find("fine_depth"), std::string::npos) << msg(o);
  o.fine_depth = 0.1;
  o.grade_width = 0;
  EXPECT_NE(msg(o).find("grade_width"), std::string::npos) << msg(o);
  o.grade_width = 0.2;
  o.h = 0;
  EXPECT_NE(msg(o).find("surface size h"), std::string::npos) << msg(o);
}

TEST(CortexEdgeSize, IsHOverNInInputUnits) {
  // The default model's H(0) = 0.042 (normalised); a surface whose largest half-extent is 56 mm
  // at 1.5 elements: 0.042 / 1.5 x 56 = 1.568 mm.
  EXPECT_DOUBLE_EQ(cortex_edge_size(0.042, 1.5, 56.0), 0.042 / 1.5 * 56.0);
  EXPECT_NEAR(cortex_edge_size(0.042, 1.5, 56.0), 1.568, 1e-12);
  EXPECT_DOUBLE_EQ(cortex_edge_size(0.084, 2.0, 1.0), 0.042);
  EXPECT_THROW(cortex_edge_size(0.042, 0.0, 1.0), UsageError);
  EXPECT_THROW(cortex_edge_size(0.042, -1.0, 1.0), UsageError);
  EXPECT_THROW(cortex_edge_size(0.042, 1.5, std::nan("")), UsageError);
  EXPECT_THROW(cortex_edge_size(-0.1, 1.5, 1.0), UsageError);
}

TEST(RunCost, StepsTetStepsSeconds) {
  const RunCostPrediction p = predict_run_cost(1e6, 5e-5, 1.0, 1e7);
  EXPECT_EQ(p.steps, 20000);
  EXPECT_DOUBLE_EQ(p.tet_steps, 2e10);
  EXPECT_DOUBLE_EQ(p.seconds, 2e3);
  EXPECT_EQ(predict_run_cost(10, 0.3, 1.0, 1).steps, 4);  // ceil(3.33)
  EXPECT_THROW(predict_run_cost(10, 0, 1, 1), UsageError);
  EXPECT_THROW(predict_run_cost(10, 1e-3, 1, 0), UsageError);
}

}  // namespace
}  // namespace cf
