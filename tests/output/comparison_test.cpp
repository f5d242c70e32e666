// The comparison file kind (host/output/comparison.hpp): write_comparison then read_comparison
// gives back both surface analyses and the correlations, with and without the resampled
// textures, at the paths docs/hdf5-schema.md §6 names.
#include "host/output/comparison.hpp"

#include <cmath>

#include "h5check_util.hpp"
#include "testutil.hpp"

namespace fs = std::filesystem;
using namespace cf;
using cf::h5::File;

namespace cf::test {
h5::SurfaceAnalysisRecord sample_surface_analysis(bool with_sphere);  // surface_analysis_test.cpp
void expect_same_surface_analysis(const h5::SurfaceAnalysisRecord& g, const h5::SurfaceAnalysisRecord& w);
}  // namespace cf::test

namespace {

h5::ComparisonRecord sample(bool with_maps) {
  h5::ComparisonRecord r;
  r.command_line = "cortexfold compare a.off b.off --texture A1curv";
  r.omp_threads = 2;
  r.a = cf::test::sample_surface_analysis(true);
  r.b = cf::test::sample_surface_analysis(with_maps);
  r.b.source = "b.off";
  r.plain_ab = 0.9123456789012345;
  r.area_ab = 0.9;
  r.plain_ba = with_maps ? 0.8 : std::nan("");
  r.area_ba = -0.25;
  r.texture = "A1curv";
  r.smooth_time = 1.5e-4;
  r.status = with_maps ? "OK" : "NODAL(B)";
  if (with_maps) {
    r.a_on_b = Eigen::VectorXd::LinSpaced(5, -1.0, 1.0 / 3.0);
    r.b_on_a = Eigen::VectorXd::LinSpaced(5, 2.0, 3.0);
    r.fallbacks_ab = 4;
    r.fallbacks_ba = 1;
  }
  return r;
}

void expect_same(const h5::ComparisonRecord& g, const h5::ComparisonRecord& w) {
  EXPECT_EQ(g.command_line, w.command_line);
  EXPECT_EQ(g.omp_threads, w.omp_threads);
  cf::test::expect_same_surface_analysis(g.a, w.a);
  cf::test::expect_same_surface_analysis(g.b, w.b);
  EXPECT_EQ(g.plain_ab, w.plain_ab);
  EXPECT_EQ(g.area_ab, w.area_ab);
  EXPECT_EQ(std::isnan(g.plain_ba), std::isnan(w.plain_ba));
  if (!std::isnan(w.plain_ba)) {
    EXPECT_EQ(g.plain_ba, w.plain_ba);
  }
  EXPECT_EQ(g.area_ba, w.area_ba);
  EXPECT_EQ(g.texture, w.texture);
  EXPECT_EQ(g.smooth_time, w.smooth_time);
  EXPECT_EQ(g.status, w.status);
  EXPECT_TRUE(g.a_on_b == w.a_on_b);
  EXPECT_TRUE(g.b_on_a == w.b_on_a);
  EXPECT_EQ(g.fallbacks_ab, w.fallbacks_ab);
  EXPECT_EQ(g.fallbacks_ba, w.fallbacks_ba);
}

}  // namespace

TEST(H5Comparison, RoundTripsWithAndWithoutResampledTextures) {
  const fs::path dir = cf::test::scratch_dir("comparison_roundtrip");
  for (bool maps : {true, false}) {
    const fs::path p = dir / (maps ? "ok.h5" : "nodal.h5");
    {
      File f = File::create(p);
      h5::write_comparison(f, sample(maps));
      f.commit();
    }
    const File f = File::open_read(p);
    expect_same(h5::read_comparison(f), sample(maps));
    EXPECT_EQ(f.attr_string("/", "status"), maps ? "OK" : "NODAL(B)");
    EXPECT_EQ(f.attr_string("/correlation", "status"), maps ? "OK" : "NODAL(B)");
    EXPECT_EQ(f.exists("/correlation/a_on_b"), maps);
    EXPECT_EQ(f.exists("/correlation/b_on_a"), maps);
    EXPECT_EQ(f.has_attr("/correlation", "fallbacks_ab"), maps);
    EXPECT_TRUE(f.exists("/A/eigen/values"));
    EXPECT_TRUE(f.exists("/B/sphere/selected"));
    if (cf::test::have_h5check()) {
      std::string out;
      EXPECT_EQ(cf::test::h5check_schema(p, &out), 0) << out;
      EXPECT_NE(out.find("kind comparison"), std::string::npos) << out;
    }
  }
}
