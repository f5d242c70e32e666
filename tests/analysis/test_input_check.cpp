// Input checks: each defect is refused with its own kind; good surfaces pass.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "host/analysis/icosphere.hpp"
#include "host/analysis/input_check.hpp"
#include "host/core/error.hpp"

using namespace cf;
using namespace cf::analysis;

namespace {
std::string kind_of(const SurfaceMesh& s) {
  try {
    require_valid_surface(s);
  } catch (const DataError& e) {
    return e.kind();
  }
  return "";
}
}  // namespace

TEST(InputCheck, IcosphereIsValid) {
  const SurfaceMesh s = make_icosphere(3);
  const SurfaceCheck c = check_surface(s);
  EXPECT_TRUE(c.ok()) << c.first_problem;
  EXPECT_EQ(c.num_vertices, 642);
  EXPECT_EQ(c.num_faces, 1280);
  EXPECT_EQ(c.num_edges, 1920);
  EXPECT_EQ(c.euler_characteristic, 2);
  EXPECT_EQ(c.components, 1);
  EXPECT_EQ(c.degenerate_faces, 0);
  EXPECT_GT(c.signed_volume, 0);
}

TEST(InputCheck, InvertedOrientationRefused) {
  SurfaceMesh s = make_icosphere(2);
  s.F.col(1).swap(s.F.col(2));
  EXPECT_EQ(kind_of(s), "inverted-surface");
}

TEST(InputCheck, OneFlippedTriangleIsInconsistent) {
  SurfaceMesh s = make_icosphere(2);
  std::swap(s.F(7, 1), s.F(7, 2));
  const SurfaceCheck c = check_surface(s);
  EXPECT_EQ(c.kind, "inconsistent-orientation");
  EXPECT_EQ(c.misoriented_edges, 3);
}

TEST(InputCheck, HoleRefused) {
  SurfaceMesh s = make_icosphere(2);
  MatX3i F = s.F.topRows(s.F.rows() - 1);
  s.F = F;
  const SurfaceCheck c = check_surface(s);
  EXPECT_EQ(c.kind, "open-surface");
  EXPECT_EQ(c.boundary_edges, 3);
}

TEST(InputCheck, TwoComponentsRefused) {
  const SurfaceMesh a = make_icosphere(1);
  SurfaceMesh s;
  s.V.resize(2 * a.V.rows(), 3);
  s.V << a.V, (a.V.rowwise() + Eigen::RowVector3d(3, 0, 0));
  s.F.resize(2 * a.F.rows(), 3);
  s.F << a.F, (a.F.array() + static_cast<index_t>(a.V.rows())).matrix();
  const SurfaceCheck c = check_surface(s);
  EXPECT_EQ(c.components, 2);
  EXPECT_EQ(c.euler_characteristic, 4);
  EXPECT_EQ(c.kind, "components");
}

TEST(InputCheck, UnreferencedVertexRefused) {
  SurfaceMesh s = make_icosphere(1);
  s.V.conservativeResize(s.V.rows() + 1, 3);
  s.V.row(s.V.rows() - 1) << 0, 0, 0;
  const SurfaceCheck c = check_surface(s);
  EXPECT_EQ(c.unreferenced_vertices, 1);
  EXPECT_EQ(c.kind, "unreferenced-vertex");
}

TEST(InputCheck, RepeatedTriangleRefused) {
  SurfaceMesh s = make_icosphere(1);
  s.F.conservativeResize(s.F.rows() + 1, 3);
  s.F.row(s.F.rows() - 1) << s.F(0, 1), s.F(0, 2), s.F(0, 0);
  const SurfaceCheck c = check_surface(s);
  EXPECT_EQ(c.repeated_faces, 1);
  EXPECT_EQ(c.kind, "repeated-triangle");
  EXPECT_EQ(c.nonmanifold_edges, 3);
}

TEST(InputCheck, BadIndicesAndNaN) {
  SurfaceMesh s = make_icosphere(1);
  s.F(3, 2) = 1000;
  EXPECT_EQ(kind_of(s), "index-range");
  s = make_icosphere(1);
  s.F(3, 2) = s.F(3, 1);
  EXPECT_EQ(kind_of(s), "degenerate-triangle");
  s = make_icosphere(1);
  s.V(5, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(kind_of(s), "nan-coordinate");
}

TEST(InputCheck, TorusHasWrongEulerCharacteristic) {
  // 8 x 8 grid torus, outward.
  const int n = 8;
  SurfaceMesh s;
  s.V.resize(n * n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double u = 2 * std::numbers::pi * i / n, v = 2 * std::numbers::pi * j / n;
      s.V.row(i * n + j) << (2 + std::cos(v)) * std::cos(u), (2 + std::cos(v)) * std::sin(u), std::sin(v);
    }
  s.F.resize(2 * n * n, 3);
  int f = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int a = i * n + j, b = ((i + 1) % n) * n + j, c = ((i + 1) % n) * n + (j + 1) % n, d = i * n + (j + 1) % n;
      s.F.row(f++) << a, b, c;
      s.F.row(f++) << a, c, d;
    }
  const SurfaceCheck c = check_surface(s);
  EXPECT_EQ(c.euler_characteristic, 0);
  EXPECT_EQ(c.boundary_edges, 0);
  EXPECT_EQ(c.misoriented_edges, 0);
  EXPECT_EQ(c.kind, "topology");
}

TEST(InputCheck, DegenerateTriangleCountedNotRefusedByDefault) {
  SurfaceMesh s = make_icosphere(2);
  // Collapse one triangle by moving a vertex onto the midpoint of its opposite edge... that
  // changes neighbours too; instead place vertex a of face 0 exactly on the segment b-c.
  const index_t a = s.F(0, 0), b = s.F(0, 1), c = s.F(0, 2);
  s.V.row(a) = 0.5 * (s.V.row(b) + s.V.row(c));
  SurfaceCheck chk = check_surface(s);
  EXPECT_GE(chk.degenerate_faces, 1);
  EXPECT_TRUE(chk.ok()) << chk.first_problem;
  SurfaceCheckOptions o;
  o.refuse_degenerate = true;
  chk = check_surface(s, o);
  EXPECT_EQ(chk.kind, "degenerate-triangle");
}
