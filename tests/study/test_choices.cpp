// Named choices (host/analysis/textures.hpp, host/analysis/operators.hpp): one table each, read
// by the CLI and the study config alike, with one message for a bad name, and listed by
// docs/configuration.md with the same names, units and order.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "host/analysis/compare.hpp"
#include "host/core/error.hpp"
#include "host/study/study_config.hpp"
#include "testutil.hpp"

namespace cf {
namespace {

using namespace cf::analysis;

std::string usage_message(const std::function<void()>& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(accepted)";
}

// The cells of the row of docs/configuration.md's "Named choices" table whose first cell is `choice`.
std::vector<std::string> doc_row(const std::string& choice) {
  const auto path =
      std::filesystem::path(cf::test::test_data_dir()).parent_path().parent_path() / "docs" / "configuration.md";
  std::ifstream is(path);
  EXPECT_TRUE(is) << path;
  std::string line;
  while (std::getline(is, line)) {
    if (line.rfind("| " + choice + " |", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    std::string c;
    while (std::getline(ss, c, '|')) cells.push_back(c);
    return cells;
  }
  ADD_FAILURE() << path << " has no row '| " << choice << " |'";
  return {};
}

// `name` (unit) pairs of a names cell, in order.
std::vector<std::pair<std::string, std::string>> names_in(const std::string& cell) {
  std::vector<std::pair<std::string, std::string>> out;
  const std::regex re("`([^`]+)`( \\(([^)]+)\\))?");
  for (auto it = std::sregex_iterator(cell.begin(), cell.end(), re); it != std::sregex_iterator(); ++it)
    out.emplace_back((*it)[1].str(), (*it)[3].str());
  return out;
}

TEST(Choices, TextureNamesRoundTripAndCoverTheEnum) {
  EXPECT_EQ(kTextures.size(), 6u);
  for (const TextureInfo& t : kTextures) {
    EXPECT_EQ(parse_texture(t.name, "x"), t.kind);
    EXPECT_EQ(to_string(t.kind), t.name);
  }
  EXPECT_EQ(texture_names(), "A1, A2, A1curv, SD, SI, CV");
  // One default for every reader of a single texture (compare, analyze), first in the study's list.
  EXPECT_EQ(kDefaultTexture, TextureKind::A1);
  EXPECT_EQ(CompareOptions{}.texture, kDefaultTexture);
  EXPECT_EQ(kStudyDefaultTextures[0], kDefaultTexture);
}

TEST(Choices, MassNamesRoundTripAndTheFirstIsTheDefault) {
  for (const MassKindInfo& m : kMassKinds) {
    EXPECT_EQ(parse_mass(m.name, "x"), m.kind);
    EXPECT_EQ(to_string(m.kind), m.name);
  }
  EXPECT_EQ(mass_names(), "consistent, lumped");
  EXPECT_EQ(kDefaultMass, MassKind::Consistent);
  EXPECT_EQ(CompareOptions{}.mass, kDefaultMass);
}

TEST(Choices, ABadNameGetsOneMessageFromTheCommandLineAndTheConfig) {
  EXPECT_EQ(usage_message([] { parse_texture("A9", "--texture"); }),
            "--texture: texture 'A9' is not one of A1, A2, A1curv, SD, SI, CV");
  EXPECT_EQ(usage_message([] { parse_mass("heavy", "--mass"); }), "--mass: 'heavy' is not one of: consistent, lumped");
  const std::string cfg = usage_message([] {
    parse_study_config("[mesh.generate]\nsize = 0.1\n[analysis]\ntextures = [\"A1\", \"A9\"]\n", "s.toml", ".");
  });
  EXPECT_EQ(cfg, "s.toml:4: analysis.textures: texture 'A9' is not one of A1, A2, A1curv, SD, SI, CV");
  EXPECT_EQ(usage_message([] { parse_texture("a1", "x"); }),
            "x: texture 'a1' is not one of A1, A2, A1curv, SD, SI, CV");
}

TEST(Choices, StudyConfigReadsEveryNameOfTheTables) {
  for (const TextureInfo& t : kTextures) {
    const StudyConfig c = parse_study_config(
        "[mesh.generate]\nsize = 0.1\n[analysis]\ntextures = [\"" + std::string(t.name) + "\"]\n", "s.toml", ".");
    ASSERT_EQ(c.textures.size(), 1u);
    EXPECT_EQ(c.textures[0], t.kind);
  }
  for (const MassKindInfo& m : kMassKinds) {
    const StudyConfig c = parse_study_config(
        "[mesh.generate]\nsize = 0.1\n[analysis]\nmass = \"" + std::string(m.name) + "\"\n", "s.toml", ".");
    EXPECT_EQ(c.compare.mass, m.kind);
  }
  const StudyConfig d = parse_study_config("[mesh.generate]\nsize = 0.1\n", "s.toml", ".");
  EXPECT_EQ(d.textures, (std::vector<TextureKind>{kStudyDefaultTextures.begin(), kStudyDefaultTextures.end()}));
  EXPECT_EQ(d.compare.mass, kDefaultMass);
}

TEST(Choices, ConfigurationDocListsTheSameTexturesWithUnits) {
  const auto row = doc_row("texture");
  ASSERT_GE(row.size(), 4u);
  const auto names = names_in(row[2]);
  ASSERT_EQ(names.size(), kTextures.size()) << row[2];
  for (size_t i = 0; i < kTextures.size(); ++i) {
    EXPECT_EQ(names[i].first, kTextures[i].name);
    EXPECT_EQ(names[i].second, kTextures[i].unit) << kTextures[i].name;
  }
}

TEST(Choices, ConfigurationDocListsTheSameMassKinds) {
  const auto row = doc_row("mass");
  ASSERT_GE(row.size(), 4u);
  const auto names = names_in(row[2]);
  ASSERT_EQ(names.size(), kMassKinds.size()) << row[2];
  for (size_t i = 0; i < kMassKinds.size(); ++i) EXPECT_EQ(names[i].first, kMassKinds[i].name);
  EXPECT_NE(row[3].find(std::string(to_string(kDefaultMass))), std::string::npos) << row[3];
}

}  // namespace
}  // namespace cf
