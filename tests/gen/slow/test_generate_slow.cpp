// Slow generation checks (about 10^6 tets): the brief's volume test at h = 0.02, and the
// default-study graded brain-proportioned ellipsoid.
#include <cmath>
#include <numbers>

#include "host/gen/generate.hpp"
#include "host/mesh/quality.hpp"
#include "host/mesh/surface_mesh.hpp"
#include "testutil.hpp"

namespace cf {
namespace {

TEST(GenerateEllipsoidSlow, TriaxialVolumeWithinOnePercentAtSize002) {
  EllipsoidSpec s;
  s.a = 1.0;
  s.b = 0.8;
  s.c = 0.6;
  s.h = 0.02;
  s.threads = 2;
  const TetMesh m = generate_ellipsoid(s);
  const double v = 4.0 / 3.0 * std::numbers::pi * s.a * s.b * s.c;
  EXPECT_LT(total_tet_volume(m), v);  // inscribed
  EXPECT_NEAR(total_tet_volume(m), v, 0.01 * v);
  const TetSurface surf = extract_surface(m);
  EXPECT_EQ(check_closed_oriented_manifold(surf.surface), "");
  EXPECT_NEAR(mean_edge_length(surf.surface), s.h, 0.2 * s.h);
  EXPECT_EQ(compute_mesh_quality(m).num_inverted, 0);
}

// The graded spec recommended for the default study (report of the generation engineer):
// brain-proportioned semi-axes, surface size h = H/1.5 with cortical thickness H = 0.042, the
// size kept within 3H of the surface, coarse core. Its tet count must stay in the 1e5..3e5
// range the solver budget assumes.
TEST(GenerateEllipsoidSlow, DefaultStudyGradedSpecStaysInBudget) {
  EllipsoidSpec s;
  s.a = 1.0;
  s.b = 0.8;
  s.c = 0.65;
  s.h = 0.028;
  s.h_core = 0.1;
  s.fine_depth = 0.126;
  s.grade_width = 0.18;
  s.threads = 2;
  const TetMesh m = generate_ellipsoid(s);
  EXPECT_GT(m.num_tets(), 100000);
  EXPECT_LT(m.num_tets(), 300000);
  const TetSurface surf = extract_surface(m);
  EXPECT_NEAR(mean_edge_length(surf.surface), s.h, 0.2 * s.h);
  const double v = 4.0 / 3.0 * std::numbers::pi * s.a * s.b * s.c;
  EXPECT_NEAR(total_tet_volume(m), v, 0.01 * v);
  // Tets in the cortex layer (depth < H, approximated by rho > 1 - H/a) have about the surface size.
  const std::vector<TetQuality> q = tet_quality_for_tets(m);
  double sum = 0;
  int n = 0;
  for (index_t e = 0; e < m.num_tets(); ++e) {
    Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
    for (int k = 0; k < 4; ++k) c += m.nodes.row(m.tets(e, k)) / 4.0;
    const double r = std::sqrt(c(0) * c(0) / (s.a * s.a) + c(1) * c(1) / (s.b * s.b) + c(2) * c(2) / (s.c * s.c));
    if (r > 1.0 - 0.042 / s.a) {
      sum += q[static_cast<size_t>(e)].mean_edge;
      ++n;
    }
  }
  ASSERT_GT(n, 0);
  EXPECT_LT(sum / n, 1.6 * s.h);
}

}  // namespace
}  // namespace cf
