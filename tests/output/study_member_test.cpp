// The study member analysis file (host/output/study_member.hpp): round trip of every field,
// the layout other tools read (paths, dtypes, shapes, the status legend), the order the figure
// groups are created in (it fixes the file's bytes), and refusals naming the file and object.
#include "host/output/study_member.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "host/core/error.hpp"
#include "host/output/schema.hpp"
#include "testutil.hpp"

using namespace cf;
using namespace cf::h5;

namespace {

// Two steps after 0, two textures, both figure parts; awkward doubles on purpose.
StudyMemberRecord sample_member(size_t ns = 3) {
  StudyMemberRecord r;
  r.a = 0.9;
  r.b = 1.0 + std::ldexp(1.0, -52);
  for (size_t s = 0; s < ns; ++s) {
    r.steps.push_back(static_cast<std::int64_t>(s * 100));
    r.frob.push_back(1.0 / 3.0 + static_cast<double>(s));
    r.frob_A.push_back(std::numeric_limits<double>::denorm_min() * static_cast<double>(s + 1));
    r.norm_b.push_back(-0.0);
    r.gi.push_back(1.25 + 1e-15 * static_cast<double>(s));
  }
  for (const char* name : {"A2", "A1"}) {  // not sorted: the configuration's order is kept
    StudyMemberTexture t;
    t.name = name;
    for (size_t s = 0; s < ns; ++s) {
      t.corr.push_back(0.99 - 0.01 * static_cast<double>(s));
      t.corr_area.push_back(0.98);
      t.corr_rev.push_back(0.97);
      t.corr_rev_area.push_back(0.96);
      t.status.push_back(s == 1 ? ComparisonStatus::Gate : ComparisonStatus::Ok);
      for (int c = 1; c <= 3; ++c) t.selection.push_back(c + static_cast<int>(s));
      t.flipped_area_fraction.push_back(1e-7);
      t.degree.push_back(1.0 - 1e-12);
      r.detail.push_back({static_cast<std::int64_t>(s * 100),
                          name,
                          s == 1 ? "GATE(B)" : "OK",
                          {1, 2, 3},
                          {3, 1, 2},
                          static_cast<std::int64_t>(s),
                          1.0 - 1e-12,
                          2.5e-4});
    }
    r.textures.push_back(t);
  }
  // Detail objects are step-major (then texture), as the study writes them.
  std::stable_sort(r.detail.begin(), r.detail.end(), [](const auto& x, const auto& y) { return x.step < y.step; });
  const size_t nv = 4;
  r.render = StudyMemberSurface{std::vector<double>(nv * 3, 0.125), std::vector<double>(nv, -2.0), "A1"};
  StudyMemberEigen e;
  e.step = r.steps[1];
  e.eigenvectors.assign(6 * nv, 0.5);
  e.positions.assign(nv * 3, 0.25);
  e.selected = {1, 3, 2};
  r.eigen_smooth = e;
  e.step = r.steps.back();
  e.selected = {2, 1, 3};
  r.eigen_folded = e;
  return r;
}

std::filesystem::path write(const std::filesystem::path& p, const StudyMemberRecord& r) {
  auto f = File::create(p);
  write_study_member(f, r);
  f.commit();
  return p;
}

haddr_t address(const File& f, const char* obj) {
  H5O_info_t info;
  EXPECT_GE(H5Oget_info_by_name2(f.id(), obj, &info, H5O_INFO_BASIC, H5P_DEFAULT), 0) << obj;
  return info.addr;
}

}  // namespace

TEST(StudyMember, RoundTripsEveryField) {
  const auto dir = cf::test::scratch_dir("study_member_roundtrip");
  const StudyMemberRecord r = sample_member();
  const StudyMemberRecord back = read_study_member(File::open_read(write(dir / "m.analysis.h5", r)));
  EXPECT_EQ(back, r);
  EXPECT_EQ(back.textures[0].name, "A2");  // configuration order, not alphabetical
  EXPECT_TRUE(std::signbit(back.norm_b[0]));
}

TEST(StudyMember, RoundTripsWithoutFigureData) {
  const auto dir = cf::test::scratch_dir("study_member_plain");
  StudyMemberRecord r = sample_member();
  r.render.reset();
  r.eigen_smooth.reset();
  r.eigen_folded.reset();
  const auto f = File::open_read(write(dir / "m.analysis.h5", r));
  EXPECT_FALSE(f.exists("/render"));
  EXPECT_EQ(read_study_member(f), r);
}

TEST(StudyMember, NaNCorrelationsAndDegreesSurvive) {
  const auto dir = cf::test::scratch_dir("study_member_nan");
  StudyMemberRecord r = sample_member();
  r.textures[0].corr[1] = NAN;
  r.detail[1].degree_member = NAN;  // JSON has no NaN: stored as null, read back as NaN
  const auto back = read_study_member(File::open_read(write(dir / "m.analysis.h5", r)));
  EXPECT_TRUE(std::isnan(back.textures[0].corr[1]));
  EXPECT_TRUE(std::isnan(back.detail[1].degree_member));
  EXPECT_EQ(back.detail[1].status, r.detail[1].status);
}

TEST(StudyMember, LayoutPathsTypesAndShapes) {
  const auto dir = cf::test::scratch_dir("study_member_layout");
  const auto f = File::open_read(write(dir / "m.analysis.h5", sample_member()));
  std::vector<hsize_t> d;
  EXPECT_EQ(f.read_int64("/steps", &d), (std::vector<std::int64_t>{0, 100, 200}));
  EXPECT_EQ(d, (std::vector<hsize_t>{3}));
  EXPECT_EQ(f.read_int32("/A1/status", &d), (std::vector<std::int32_t>{0, 3, 0}));  // GATE = 3
  f.read_int32("/A1/selection", &d);
  EXPECT_EQ(d, (std::vector<hsize_t>{3, 3}));
  f.read_double("/render/eigen/smooth/eigenvectors", &d);
  EXPECT_EQ(d, (std::vector<hsize_t>{6, 4}));
  f.read_double("/render/positions", &d);
  EXPECT_EQ(d, (std::vector<hsize_t>{4, 3}));
  EXPECT_EQ(f.attr_string("/render", "texture"), "A1");
  EXPECT_EQ(f.attr_int("/render/eigen/folded", "step"), 200);
  EXPECT_DOUBLE_EQ(f.attr_double("/", "a"), 0.9);
  for (const char* p : {"/frob", "/frob_A", "/norm_b", "/gi", "/A2/corr", "/A2/corr_area", "/A2/corr_rev",
                        "/A2/corr_rev_area", "/A2/flipped_area_fraction", "/A2/degree", "/detail_json"})
    EXPECT_TRUE(f.exists(p)) << p;
  EXPECT_NE(f.read_string("/detail_json").find("\"selection_reference\":[3,1,2]"), std::string::npos);
}

TEST(StudyMember, FigureGroupsAreCreatedInSnapshotOrder) {
  const auto dir = cf::test::scratch_dir("study_member_order");
  {  // 3 steps: eigenfunctions at step 100, then the member surface and eigenfunctions at 200
    const auto f = File::open_read(write(dir / "three.h5", sample_member(3)));
    EXPECT_LT(address(f, "/render/eigen/smooth/eigenvectors"), address(f, "/render/positions"));
    EXPECT_LT(address(f, "/render/positions"), address(f, "/render/eigen/folded/eigenvectors"));
    EXPECT_LT(address(f, "/render/eigen/folded/selected"), address(f, "/steps"));
  }
  {  // 2 steps: both at step 100; the member surface first
    StudyMemberRecord r = sample_member(2);
    r.eigen_folded.reset();
    const auto f = File::open_read(write(dir / "two.h5", r));
    EXPECT_LT(address(f, "/render/positions"), address(f, "/render/eigen/smooth/eigenvectors"));
  }
}

TEST(StudyMember, StatusTableAndLegend) {
  EXPECT_EQ(status_codes_legend(), "0=OK 1=NODAL 2=EIGEN 3=GATE 4=CONSTANT 5=OTHER");
  for (size_t i = 0; i < kComparisonStatuses.size(); ++i) {
    EXPECT_EQ(static_cast<size_t>(kComparisonStatuses[i].status), i);
    EXPECT_EQ(status_from_name(kComparisonStatuses[i].name), kComparisonStatuses[i].status);
    EXPECT_EQ(status_name(kComparisonStatuses[i].status), kComparisonStatuses[i].name);
  }
  EXPECT_EQ(status_from_name("NODAL(A)"), ComparisonStatus::Other);  // exact names only
  EXPECT_EQ(status_from_name("NONFINITE"), ComparisonStatus::Other);
}

TEST(StudyMember, WriterRefusesArraysOfTheWrongLength) {
  const auto dir = cf::test::scratch_dir("study_member_bad");
  StudyMemberRecord r = sample_member();
  r.gi.pop_back();
  auto f = File::create(dir / "m.h5");
  EXPECT_THROW(write_study_member(f, r), std::invalid_argument);
}

TEST(StudyMember, ReaderRefusesUnknownStatusCodesNamingFileAndObject) {
  const auto dir = cf::test::scratch_dir("study_member_badcode");
  const auto p = write(dir / "m.analysis.h5", sample_member());
  {
    auto f = File::open_update(p);
    f.write("/A1/status", std::vector<std::int32_t>{0, 9, 0}, {3});
    f.commit();
  }
  try {
    read_study_member(File::open_read(p));
    ADD_FAILURE() << "accepted status code 9";
  } catch (const DataError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("m.analysis.h5"), std::string::npos) << w;
    EXPECT_NE(w.find("/A1/status holds 9"), std::string::npos) << w;
  }
}

TEST(StudyMember, ReaderRefusesAShortArrayNamingIt) {
  const auto dir = cf::test::scratch_dir("study_member_short");
  const auto p = write(dir / "m.analysis.h5", sample_member());
  {
    auto f = File::open_update(p);
    f.write("/gi", std::vector<double>{1.0}, {1});
    f.commit();
  }
  try {
    read_study_member(File::open_read(p));
    ADD_FAILURE() << "accepted a /gi of 1 value for 3 steps";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("/gi has 1 values, expected 3"), std::string::npos) << e.what();
  }
}

TEST(StudyMember, IdentityRoundTripsAsThreeRootAttributes) {
  const auto dir = cf::test::scratch_dir("study_member_identity");
  StudyMemberRecord r = sample_member();
  EXPECT_FALSE(read_study_member(File::open_read(write(dir / "plain.analysis.h5", r))).identity.has_value());
  r.identity = StudyMemberIdentity{"aaaabbbbccccdddd", "1111222233334444", "5555666677778888"};
  const auto f = File::open_read(write(dir / "m.analysis.h5", r));
  EXPECT_EQ(read_study_member(f), r);
  EXPECT_EQ(f.attr_string("/", "run_hash"), "aaaabbbbccccdddd");
  EXPECT_EQ(f.attr_string("/", "member_run_hash"), "1111222233334444");
  EXPECT_EQ(f.attr_string("/", "reference_run_hash"), "5555666677778888");
  EXPECT_EQ(read_run_hash(f), "aaaabbbbccccdddd");
}

TEST(StudyMember, WavelengthArraysRoundTripAndAreNotATexture) {
  const auto dir = cf::test::scratch_dir("study_member_wavelength");
  StudyMemberRecord r = sample_member();
  r.wavelength = {0.5, NAN, 0.25 + 1e-16};
  r.wavelength_degree = {7, 0, 12};
  const auto f = File::open_read(write(dir / "m.analysis.h5", r));
  EXPECT_TRUE(f.exists("/wavelength") && f.exists("/wavelength_degree"));
  const StudyMemberRecord back = read_study_member(f);
  EXPECT_EQ(back.textures.size(), 2u);  // /wavelength is not read as a texture group
  EXPECT_EQ(back.wavelength[0], 0.5);
  EXPECT_TRUE(std::isnan(back.wavelength[1]));
  EXPECT_EQ(back.wavelength[2], r.wavelength[2]);
  EXPECT_EQ(back.wavelength_degree, r.wavelength_degree);
  // without them (the default) nothing is written
  EXPECT_FALSE(File::open_read(write(dir / "plain.analysis.h5", sample_member())).exists("/wavelength"));
  // one per step, both or neither
  r.wavelength_degree.pop_back();
  auto g = File::create(dir / "bad.analysis.h5");
  EXPECT_THROW(write_study_member(g, r), std::invalid_argument);
}
