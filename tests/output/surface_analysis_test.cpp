// The surface-analysis layout (host/output/surface_analysis.hpp): a group round-trips bit for bit
// with and without a spherical map, /analysis/<step> groups are named like the snapshots and a
// refused surface keeps only its status, and inconsistent lengths are rejected before writing.
#include "host/output/surface_analysis.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "h5check_util.hpp"
#include "host/core/error.hpp"
#include "testutil.hpp"

namespace fs = std::filesystem;
using namespace cf;
using cf::h5::File;

namespace {
using cf::test::same_bits;

Eigen::VectorXd ramp(Eigen::Index n, double seed) {
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = std::cos(seed * static_cast<double>(i + 1)) / 7.0;
  return v;
}

}  // namespace

namespace cf::test {

// A 5-vertex, 3-eigenpair analysis with awkward values everywhere.
h5::SurfaceAnalysisRecord sample_surface_analysis(bool with_sphere) {
  h5::SurfaceAnalysisRecord r;
  r.source = "surf.off step 100 (\xC2\xB5m)";
  r.status = with_sphere ? "OK" : "NODAL";
  r.area = 12.566370614359172;
  r.volume = 4.1887902047863905;
  r.hull_area = 12.0 + 1e-15;
  r.gyrification_index = r.area / r.hull_area;
  r.degenerate_triangles = 2;
  r.clamped_triangles = 1;
  r.a1 = ramp(5, 0.3);
  r.a1_curv = ramp(5, 0.7);
  r.a2 = ramp(5, 1.1);
  r.texture = "A1curv";
  r.texture_smoothed = ramp(5, 1.9);
  r.smooth_time = 5e-4 / 3;
  r.smooth_steps = 10;
  r.eigenvalues = Eigen::Vector3d(-1e-14, 2.0000000000000004, 2.1);
  r.eigenvectors.resize(5, 3);
  for (Eigen::Index i = 0; i < 15; ++i) r.eigenvectors.data()[i] = std::sqrt(static_cast<double>(i) + 0.5);
  r.mass = "lumped";
  r.shift = -1e-3;
  r.tol = 1e-10;
  r.n_requested = 3;
  r.backend = "eigen-simplicial-ldlt";
  r.max_residual = 3e-11;
  r.orthonormality_error = 1e-15;
  r.lambda0_ratio = 5e-15;
  r.nodal_domains = {2, 2, 3, 2, 4, 2};
  r.selected = {1, 3, 2};
  r.signs = {1, -1, 1};
  r.corr = {0.99, -0.98, 0.97};
  if (with_sphere) {
    r.sphere.resize(5, 3);
    for (Eigen::Index i = 0; i < 15; ++i) r.sphere.data()[i] = std::sin(static_cast<double>(i));
  }
  r.sphere_status = with_sphere ? "OK" : "NODAL";
  r.flipped = with_sphere ? 0 : 3;
  r.flipped_area_fraction = 1.0 / 3.0;
  r.degree = 0.9999999999;
  r.min_spherical_area = 1e-3;
  r.max_spherical_area = 0.5;
  r.gate_passed = with_sphere;
  return r;
}

void expect_same_surface_analysis(const h5::SurfaceAnalysisRecord& g, const h5::SurfaceAnalysisRecord& w) {
  EXPECT_EQ(g.source, w.source);
  EXPECT_EQ(g.status, w.status);
  EXPECT_EQ(g.area, w.area);
  EXPECT_EQ(g.volume, w.volume);
  EXPECT_EQ(g.hull_area, w.hull_area);
  EXPECT_EQ(g.gyrification_index, w.gyrification_index);
  EXPECT_EQ(g.degenerate_triangles, w.degenerate_triangles);
  EXPECT_EQ(g.clamped_triangles, w.clamped_triangles);
  EXPECT_TRUE(same_bits(g.a1, w.a1));
  EXPECT_TRUE(same_bits(g.a1_curv, w.a1_curv));
  EXPECT_TRUE(same_bits(g.a2, w.a2));
  EXPECT_EQ(g.texture, w.texture);
  EXPECT_TRUE(same_bits(g.texture_smoothed, w.texture_smoothed));
  EXPECT_EQ(g.smooth_time, w.smooth_time);
  EXPECT_EQ(g.smooth_steps, w.smooth_steps);
  EXPECT_TRUE(same_bits(g.eigenvalues, w.eigenvalues));
  EXPECT_TRUE(same_bits(g.eigenvectors, w.eigenvectors));
  EXPECT_EQ(g.mass, w.mass);
  EXPECT_EQ(g.shift, w.shift);
  EXPECT_EQ(g.tol, w.tol);
  EXPECT_EQ(g.n_requested, w.n_requested);
  EXPECT_EQ(g.backend, w.backend);
  EXPECT_EQ(g.max_residual, w.max_residual);
  EXPECT_EQ(g.orthonormality_error, w.orthonormality_error);
  EXPECT_EQ(g.lambda0_ratio, w.lambda0_ratio);
  EXPECT_EQ(g.nodal_domains, w.nodal_domains);
  EXPECT_EQ(g.selected, w.selected);
  EXPECT_EQ(g.signs, w.signs);
  EXPECT_EQ(g.corr, w.corr);
  EXPECT_TRUE(same_bits(g.sphere, w.sphere));
  EXPECT_EQ(g.sphere_status, w.sphere_status);
  EXPECT_EQ(g.flipped, w.flipped);
  EXPECT_EQ(g.flipped_area_fraction, w.flipped_area_fraction);
  EXPECT_EQ(g.degree, w.degree);
  EXPECT_EQ(g.min_spherical_area, w.min_spherical_area);
  EXPECT_EQ(g.max_spherical_area, w.max_spherical_area);
  EXPECT_EQ(g.gate_passed, w.gate_passed);
}

}  // namespace cf::test

TEST(H5SurfaceAnalysis, GroupRoundTripsBitExactlyWithAndWithoutSphere) {
  const fs::path p = cf::test::scratch_dir("surface_analysis_roundtrip") / "a.h5";
  {
    File f = File::create(p);
    h5::write_surface_analysis(f, "/A", cf::test::sample_surface_analysis(true));
    h5::write_surface_analysis(f, "/B", cf::test::sample_surface_analysis(false));
    f.commit();
  }
  const File f = File::open_read(p);
  cf::test::expect_same_surface_analysis(h5::read_surface_analysis(f, "/A"), cf::test::sample_surface_analysis(true));
  cf::test::expect_same_surface_analysis(h5::read_surface_analysis(f, "/B"), cf::test::sample_surface_analysis(false));
  // The documented names (docs/hdf5-schema.md §3).
  EXPECT_TRUE(f.exists("/A/textures/A1_curv"));
  EXPECT_TRUE(f.exists("/A/textures/A1curv_smoothed"));
  EXPECT_EQ(f.attr_int("/A/textures/A1curv_smoothed", "steps"), 10);
  EXPECT_EQ(f.dims("/A/eigen/vectors"), (std::vector<hsize_t>{5, 3}));
  EXPECT_EQ(f.read_double("/A/eigen/vectors")[1], std::sqrt(5.5));  // row-major: (0, 1) = column-major entry 5
  EXPECT_EQ(f.attr_string("/A/eigen", "backend"), "eigen-simplicial-ldlt");
  EXPECT_TRUE(f.exists("/A/sphere/coords"));
  EXPECT_FALSE(f.exists("/B/sphere/coords"));
  EXPECT_EQ(f.attr_int("/A/sphere", "gate_passed"), 1);
}

TEST(H5SurfaceAnalysis, SnapshotGroupsAreNamedLikeSnapshotsAndRefusalsKeepTheirReason) {
  const fs::path p = cf::test::scratch_dir("surface_analysis_snapshots") / "r.h5";
  {
    File f = File::create(p);
    h5::SnapshotAnalysisRecord ok;
    ok.step = 100;
    ok.analysis = cf::test::sample_surface_analysis(true);
    ok.mapped_back = true;
    h5::write_snapshot_analysis(f, ok);
    h5::SnapshotAnalysisRecord refused;
    refused.step = 7;
    refused.refused = "surf step 7: triangles 3 and 9 intersect";
    h5::write_snapshot_analysis(f, refused);
    f.commit();
  }
  const File f = File::open_read(p);
  EXPECT_EQ(h5::snapshot_analysis_group(100), "/analysis/000100");
  EXPECT_EQ(h5::list_snapshot_analyses(f), (std::vector<std::int64_t>{7, 100}));
  EXPECT_TRUE(h5::has_snapshot_analysis(f, 7));
  EXPECT_FALSE(h5::has_snapshot_analysis(f, 8));
  EXPECT_EQ(f.attr_int("/analysis/000100", "mapped_back"), 1);
  EXPECT_EQ(f.attr_string("/analysis/000007", "status"), "INPUT: surf step 7: triangles 3 and 9 intersect");
  EXPECT_EQ(f.list("/analysis/000007"), std::vector<std::string>{});
  const h5::SnapshotAnalysisRecord a = h5::read_snapshot_analysis(f, 100), b = h5::read_snapshot_analysis(f, 7);
  ASSERT_TRUE(a.analysis.has_value());
  EXPECT_TRUE(a.mapped_back);
  EXPECT_EQ(a.status(), "OK");
  cf::test::expect_same_surface_analysis(*a.analysis, cf::test::sample_surface_analysis(true));
  EXPECT_FALSE(b.analysis.has_value());
  EXPECT_EQ(b.refused, "surf step 7: triangles 3 and 9 intersect");
  EXPECT_EQ(b.status(), "INPUT: surf step 7: triangles 3 and 9 intersect");
  EXPECT_THROW(h5::read_snapshot_analysis(f, 8), DataError);
}

TEST(H5SurfaceAnalysis, PerVertexArraysOfDifferentLengthsAreRejected) {
  const fs::path p = cf::test::scratch_dir("surface_analysis_bad") / "a.h5";
  File f = File::create(p);
  h5::SurfaceAnalysisRecord r = cf::test::sample_surface_analysis(true);
  r.a2 = ramp(4, 1.0);
  try {
    h5::write_surface_analysis(f, "/A", r);
    FAIL() << "no invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("a2 has 4 rows for 5 vertices"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(f.exists("/A"));
}
