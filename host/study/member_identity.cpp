#include "host/study/member_identity.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "host/core/error.hpp"

namespace cf {
namespace fs = std::filesystem;

bool member_matches(const fs::path& file, const std::string& expected_hash, std::string* why,
                    const RunIdentity* expected) {
  auto no = [&](std::string reason) {
    if (why) *why = std::move(reason);
    return false;
  };
  std::error_code ec;
  if (!fs::exists(file, ec)) return no("");
  try {
    const h5::File f = h5::File::open_read(file);
    if (!f.has_attr("/", kRunHashAttr))
      return no(file.string() + " records no run hash (written by an older cortexfold)");
    const std::string h = f.attr_string("/", kRunHashAttr);
    if (h == expected_hash) return true;
    std::string detail;
    if (expected && f.has_attr("/", kRunIdentityAttr)) {
      try {
        detail = ": " + describe_identity_difference(
                            RunIdentity::from_json(f.attr_string("/", kRunIdentityAttr), file.string()), *expected,
                            "the file", "this study");
      } catch (const DataError&) {
        detail.clear();
      }
    }
    return no(fmt::format("{} belongs to another run (run hash {}, this study's {}){}", file.string(), h, expected_hash,
                          detail));
  } catch (const Error& e) {
    return no(file.string() + " is not a complete result (" + e.what() + ")");
  }
}

RunIdentity member_run_identity(const TetMesh& mesh, const Normalization& norm, const SimConfig& sim, const Member& m,
                                long long steps, const std::vector<long long>& snapshot_steps) {
  return run_identity(mesh, norm, sim, m.a, m.b, steps, snapshot_steps, false);
}

std::string member_analysis_hash(const std::string& member_hash, const std::string& reference_hash,
                                 const std::string& study_toml, bool member_render, bool reference_render) {
  std::string analysis_table;
  try {
    const toml::table root = toml::parse(study_toml);
    if (const toml::table* t = root["analysis"].as_table()) {
      std::ostringstream os;
      os << *t;  // keys in sorted order: the same table gives the same text
      analysis_table = os.str();
    }
  } catch (const toml::parse_error&) {
    analysis_table = study_toml;  // unparsable here (validated by the study already): the text itself
  }
  RunIdentity id;
  id.entries = {{"member.run_hash", member_hash},
                {"reference.run_hash", reference_hash},
                {"study.analysis", analysis_table},
                {"render.member", member_render ? "true" : "false"},
                {"render.reference", reference_render ? "true" : "false"}};
  return id.hash();
}

void write_member_analysis_identity(h5::File& f, const std::string& analysis_hash, const std::string& member_hash,
                                    const std::string& reference_hash) {
  f.set_attr("/", kRunHashAttr, analysis_hash);
  f.set_attr("/", "member_run_hash", member_hash);
  f.set_attr("/", "reference_run_hash", reference_hash);
}

void write_summary_member_hashes(h5::File& summary, const std::vector<Member>& members,
                                 const std::vector<fs::path>& results, const std::vector<fs::path>& analyses) {
  nlohmann::ordered_json r = nlohmann::ordered_json::object(), a = nlohmann::ordered_json::object();
  for (size_t i = 0; i < members.size(); ++i) {
    const auto hash_of = [](const fs::path& p) {
      const h5::File f = h5::File::open_read(p);
      return f.has_attr("/", kRunHashAttr) ? f.attr_string("/", kRunHashAttr) : std::string();
    };
    r[members[i].name()] = hash_of(results[i]);
    a[members[i].name()] = hash_of(analyses[i]);
  }
  summary.set_attr("/", "member_run_hashes", r.dump());
  summary.set_attr("/", "member_analysis_hashes", a.dump());
}

}  // namespace cf
