// The study summary (host/output/study_summary.hpp): round trip of every field, the layout the
// figure script reads, and refusals naming the file and object.
#include "host/output/study_summary.hpp"

#include <cmath>
#include <stdexcept>

#include "host/core/error.hpp"
#include "testutil.hpp"

using namespace cf;
using namespace cf::h5;

namespace {

StudyMemberDetail detail(std::int64_t step, const char* tex, const char* status) {
  return {step, tex, status, {1, 2, 3}, {2, 3, 1}, 0, 1.0, 1e-3 / 3.0};
}

// ns = 2 steps, na = 2, nb = 3 (cells = 12), textures A1 then A1curv.
StudySummaryRecord sample_summary() {
  StudySummaryRecord r;
  r.command_line = "cortexfold study s.toml";
  r.omp_threads = 2;
  r.config_toml = "[grid]\na_values = [1.0, 1.1]\n";
  r.config_json = "{\"growth\":{}}";
  r.study = "unit";
  r.dt = 2.2360679774997896e-05;
  r.reference_member = 1;
  r.grid_a = {1.0, 1.1};
  r.grid_b = {0.9, 1.0, 1.1};
  r.steps = {0, 40};
  r.t = {0.0, 40 * r.dt};
  const size_t cells = 12;
  for (size_t i = 0; i < cells; ++i) {
    r.frob.push_back(0.01 * static_cast<double>(i));
    r.frob_A.push_back(0.02 * static_cast<double>(i));
    r.norm_b.push_back(1e-300 * static_cast<double>(i));
    r.gi.push_back(1.0 + 1.0 / static_cast<double>(i + 3));
  }
  for (const char* n : {"A1", "A1curv"}) {
    StudySummaryTexture t;
    t.name = n;
    for (size_t i = 0; i < cells; ++i) {
      const double x = 1.0 - 0.001 * static_cast<double>(i);
      t.corr_plain.push_back(x);
      t.corr_area.push_back(x - 1e-9);
      t.corr_reverse_plain.push_back(x - 2e-9);
      t.corr_reverse_area.push_back(x - 3e-9);
      t.flipped_area_fraction.push_back(0);
      t.degree.push_back(1);
      t.status.push_back(i == 5 ? ComparisonStatus::Nodal : ComparisonStatus::Ok);
      for (int c = 1; c <= 3; ++c) t.selection.push_back(c);
    }
    r.textures.push_back(t);
  }
  // Name order (how they are read back).
  for (const char* m : {"a1.0000_b0.9000", "a1.0000_b1.0000", "a1.1000_b1.1000"})
    r.members.emplace_back(m, std::vector<StudyMemberDetail>{detail(0, "A1", "OK"), detail(0, "A1curv", "OK"),
                                                             detail(40, "A1", "NODAL(B)"), detail(40, "A1curv", "OK")});
  r.render_step = 40;
  r.render_texture = "A1curv";
  r.triangles = {0, 1, 2, 0, 2, 3, 0, 3, 1, 1, 3, 2};
  r.render_members.push_back({"a1.0000_b0.9000", 1.0, 0.9, std::vector<double>(12, 0.5), std::vector<double>(4, 1.5)});
  r.render_members.push_back({"a1.1000_b1.1000", 1.1, 1.1, std::vector<double>(12, -0.5), std::vector<double>(4, 2.5)});
  StudyMemberEigen e;
  e.step = 40;
  e.eigenvectors.assign(24, 0.75);
  e.positions.assign(12, 0.125);
  e.selected = {3, 2, 1};
  r.eigen_smooth = e;
  return r;
}

std::filesystem::path write(const std::filesystem::path& p, const StudySummaryRecord& r) {
  auto f = File::create(p);
  write_study_summary(f, r);
  f.commit();
  return p;
}

}  // namespace

TEST(StudySummary, RoundTripsEveryField) {
  const auto dir = cf::test::scratch_dir("study_summary_roundtrip");
  const StudySummaryRecord r = sample_summary();
  EXPECT_EQ(read_study_summary(File::open_read(write(dir / "summary.h5", r))), r);
}

TEST(StudySummary, LayoutTheFigureScriptReads) {
  const auto dir = cf::test::scratch_dir("study_summary_layout");
  const auto f = File::open_read(write(dir / "summary.h5", sample_summary()));
  std::vector<hsize_t> d;
  f.read_double("/corr/A1curv/plain", &d);
  EXPECT_EQ(d, (std::vector<hsize_t>{2, 2, 3}));
  f.read_int32("/selection/A1", &d);
  EXPECT_EQ(d, (std::vector<hsize_t>{2, 2, 3, 3}));
  EXPECT_EQ(f.read_int32("/status/A1")[5], 1);  // NODAL
  EXPECT_EQ(f.attr_string("/status/A1", "codes"), "0=OK 1=NODAL 2=EIGEN 3=GATE 4=CONSTANT 5=OTHER");
  EXPECT_EQ(f.attr_string("/", "study"), "unit");
  EXPECT_EQ(f.attr_int("/", "reference_member"), 1);
  EXPECT_EQ(f.attr_int("/render/members", "step"), 40);
  EXPECT_EQ(f.attr_string("/render/members", "texture"), "A1curv");
  f.read_int32("/render/members/a1.1000_b1.1000/triangles", &d);
  EXPECT_EQ(d, (std::vector<hsize_t>{4, 3}));
  f.read_double("/render/eigen/smooth/eigenvectors", &d);
  EXPECT_EQ(d, (std::vector<hsize_t>{6, 4}));
  EXPECT_FALSE(f.exists("/render/eigen/folded"));
  for (const char* p :
       {"/grid/a", "/grid/b", "/steps", "/t", "/frob", "/frob_A", "/norm_b", "/gi", "/corr_reverse/A1/area",
        "/map/A1/flipped_area_fraction", "/map/A1/degree", "/members_json", "/config/toml", "/config/json"})
    EXPECT_TRUE(f.exists(p)) << p;
  EXPECT_TRUE(f.has_attr("/", "created_utc"));
  EXPECT_EQ(f.read_string("/members_json").rfind("{\"a1.0000_b0.9000\":[{", 0), 0u);
}

TEST(StudySummary, NoRenderedMemberMeansNoTextureAttribute) {
  const auto dir = cf::test::scratch_dir("study_summary_norender");
  StudySummaryRecord r = sample_summary();
  r.render_members.clear();
  r.render_texture.clear();
  r.eigen_smooth.reset();
  r.triangles.clear();
  const auto f = File::open_read(write(dir / "summary.h5", r));
  EXPECT_TRUE(f.exists("/render/members"));
  EXPECT_FALSE(f.has_attr("/render/members", "texture"));
  EXPECT_EQ(read_study_summary(f), r);
}

TEST(StudySummary, WriterRefusesGridsOfTheWrongSize) {
  const auto dir = cf::test::scratch_dir("study_summary_bad");
  StudySummaryRecord r = sample_summary();
  r.textures[1].corr_area.pop_back();
  auto f = File::create(dir / "summary.h5");
  EXPECT_THROW(write_study_summary(f, r), std::invalid_argument);
}

TEST(StudySummary, ReaderRefusesAWrongSizedGridNamingIt) {
  const auto dir = cf::test::scratch_dir("study_summary_short");
  const auto p = write(dir / "summary.h5", sample_summary());
  {
    auto f = File::open_update(p);
    f.write("/corr/A1/area", std::vector<double>(5, 0.5), {5});
    f.commit();
  }
  try {
    read_study_summary(File::open_read(p));
    ADD_FAILURE() << "accepted a 5-value grid";
  } catch (const DataError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("summary.h5"), std::string::npos) << w;
    EXPECT_NE(w.find("/corr/A1/area has 5 values, expected 12"), std::string::npos) << w;
  }
}

TEST(StudySummary, MemberHashesRoundTripInMemberOrderAsJsonObjects) {
  const auto dir = cf::test::scratch_dir("study_summary_hashes");
  StudySummaryRecord r = sample_summary();
  r.member_run_hashes = {{"a1.1000_b0.9000", "00000000000000ff"}, {"a1.0000_b0.9000", "0000000000000001"}};
  r.member_analysis_hashes = {{"a1.1000_b0.9000", "00000000000000ee"}, {"a1.0000_b0.9000", ""}};
  const auto p = write(dir / "summary.h5", r);
  {
    const auto f = File::open_read(p);
    EXPECT_EQ(read_study_summary(f), r);
    EXPECT_EQ(f.attr_string("/", "member_run_hashes"),
              R"({"a1.1000_b0.9000":"00000000000000ff","a1.0000_b0.9000":"0000000000000001"})");
    EXPECT_EQ(f.attr_string("/", "member_analysis_hashes"),
              R"({"a1.1000_b0.9000":"00000000000000ee","a1.0000_b0.9000":""})");
  }
  {
    auto f = File::open_update(p);
    f.set_attr("/", "member_run_hashes", std::string(R"({"a1.1000_b0.9000":7})"));
    f.commit();
  }
  try {
    read_study_summary(File::open_read(p));
    ADD_FAILURE() << "accepted a hash that is not a string";
  } catch (const DataError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("summary.h5: attribute member_run_hashes: the value of 'a1.1000_b0.9000' is not a string"),
              std::string::npos)
        << w;
  }
}

TEST(StudySummary, WavelengthGridsRoundTripWithTheGridShape) {
  const auto dir = cf::test::scratch_dir("study_summary_wavelength");
  StudySummaryRecord r = sample_summary();
  EXPECT_FALSE(File::open_read(write(dir / "plain.h5", r)).exists("/wavelength"));  // off by default
  for (size_t i = 0; i < 12; ++i) {
    r.wavelength.push_back(i == 4 ? NAN : 0.1 * static_cast<double>(i + 1));
    r.wavelength_degree.push_back(i == 4 ? 0 : static_cast<double>(3 + i));
  }
  const auto f = File::open_read(write(dir / "summary.h5", r));
  EXPECT_EQ(f.dims("/wavelength"), (std::vector<hsize_t>{2, 2, 3}));
  const StudySummaryRecord back = read_study_summary(f);
  EXPECT_TRUE(std::isnan(back.wavelength[4]));
  StudySummaryRecord cmp = back;
  cmp.wavelength[4] = r.wavelength[4] = 0;  // NaN != NaN: compare the rest exactly
  EXPECT_EQ(cmp, r);
  r.wavelength.pop_back();
  auto g = File::create(dir / "bad.h5");
  EXPECT_THROW(write_study_summary(g, r), std::invalid_argument);
}
