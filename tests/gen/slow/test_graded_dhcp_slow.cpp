// The dHCP fetal brain (../shared/data) meshed at H/1.5 of the default model: graded against
// uniform at the same surface edge (measured 111 126 against 418 126 tets). The two meshes take
// about a minute at 2 threads, hence the slow label.
#include <chrono>
#include <cstdio>

#include "host/gen/generate.hpp"
#include "host/io/mesh_io.hpp"
#include "host/mesh/quality.hpp"
#include "host/mesh/surface_mesh.hpp"
#include "host/mesh/surface_prep.hpp"
#include "testutil.hpp"

namespace cf {
namespace {

TEST(GradedSurfaceMeshSlow, DhcpBrainGradedSeveralTimesSmallerThanUniformAtHOver1p5) {
  CF_REQUIRE_SHARED(path, "dhcp_fetal_brain.mesh");
  const SurfaceMesh s = extract_surface(load_tet_mesh(path)).surface;
  const double scale = predicted_normalization_scale(s);
  SurfaceMeshingOptions uni;
  uni.h = cortex_edge_size(0.042, 1.5, scale);  // default model's H(0)
  uni.threads = 2;
  SurfaceMeshingOptions gr = uni;
  // docs/meshing.md's thin band: 2 H(0) = 3 h at the surface size, core 8 h, reached 8.7 h
  // deeper (gradient 0.8). The defaults (4.5 h, 4 h, 7.5 h) give 2.2 x fewer tets than uniform.
  gr.h_core = 8 * gr.h;
  gr.fine_depth = 3 * gr.h;
  gr.grade_width = 8.7 * gr.h;
  const auto t0 = std::chrono::steady_clock::now();
  const TetMesh mg = mesh_surface_interior(s, gr);
  const auto t1 = std::chrono::steady_clock::now();
  const TetMesh mu = mesh_surface_interior(s, uni);
  const auto t2 = std::chrono::steady_clock::now();
  std::printf("dHCP h = %.4g mm: graded %d nodes %d tets %.1f s; uniform %d nodes %d tets %.1f s\n", gr.h,
              mg.num_nodes(), mg.num_tets(), std::chrono::duration<double>(t1 - t0).count(), mu.num_nodes(),
              mu.num_tets(), std::chrono::duration<double>(t2 - t1).count());
  EXPECT_LT(3.0 * mg.num_tets(), mu.num_tets());
  const TetSurface sg = extract_surface(mg), su = extract_surface(mu);
  const double ratio = static_cast<double>(sg.surface.num_vertices()) / su.surface.num_vertices();
  EXPECT_GT(ratio, 0.8);
  EXPECT_LT(ratio, 1.25);
  EXPECT_NEAR(total_tet_volume(mg), enclosed_volume(s), 0.01 * enclosed_volume(s));
  EXPECT_NEAR(mean_edge_length(sg.surface), gr.h, 0.2 * gr.h);
  EXPECT_EQ(compute_mesh_quality(mg).num_inverted, 0);
}

}  // namespace
}  // namespace cf
