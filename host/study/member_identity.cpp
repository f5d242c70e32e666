#include "host/study/member_identity.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "host/core/error.hpp"
#include "host/output/schema.hpp"
#include "host/sim/sim_config.hpp"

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
    const std::optional<std::string> h = h5::read_run_hash(f);
    if (!h) return no(file.string() + " records no run hash (written by an older cortexfold)");
    if (*h == expected_hash) return true;
    std::string detail;
    if (expected) {
      try {
        if (const auto stored = h5::read_run_identity(f))
          detail = ": " + describe_identity_difference(RunIdentity::from_json(stored->json, file.string()), *expected,
                                                       "the file", "this study");
      } catch (const DataError&) {
        detail.clear();
      }
    }
    return no(fmt::format("{} belongs to another run (run hash {}, this study's {}){}", file.string(), *h,
                          expected_hash, detail));
  } catch (const Error& e) {
    return no(file.string() + " is not a complete result (" + e.what() + ")");
  }
}

namespace {
// "file:line: snapshots.t" (or .steps) for messages; the file's [snapshots] when the key came from
// the defaults.
std::string snapshots_where(const StudyConfig& cfg) {
  return cfg.snapshots_where.empty() ? cfg.source + ": [snapshots]" : cfg.snapshots_where;
}
}  // namespace

std::vector<long long> requested_snapshot_steps(const StudyConfig& cfg, double dt, const std::string& who) {
  const std::string where = snapshots_where(cfg);
  for (long long s : cfg.snapshot_steps)
    if (static_cast<double>(s) > kMaxSteps)
      throw UsageError(
          fmt::format("{}: {}step {} is more than {:g} steps; a member would never finish", where, who, s, kMaxSteps));
  std::vector<long long> req = cfg.snapshot_steps;
  for (double t : cfg.snapshot_t) {
    const double steps = t / dt;
    if (!(steps <= kMaxSteps))
      throw UsageError(
          fmt::format("{}: {}t = {:g} is {:.3g} steps of dt = {:.6g}, more than {:g}; a member would never finish",
                      where, who, t, steps, dt, kMaxSteps));
    req.push_back(std::llround(steps));
  }
  return req;
}

std::vector<MemberRun> plan_member_runs(const StudyConfig& cfg, const std::vector<Member>& members,
                                        const SimConfig& sim, double dt, long long steps,
                                        const std::vector<long long>& snapshot_steps) {
  std::vector<MemberRun> runs;
  runs.reserve(members.size());
  for (const Member& m : members) {
    MemberRun r{sim, dt, steps, snapshot_steps};
    if (!m.params.empty()) {
      // Shortest round-trip text: the key gets the axis value bit for bit.
      for (const auto& [key, v] : m.params) apply_config_assignment(fmt::format("{}={}", key, v), r.sim);
      r.dt = r.sim.solver.time_step();
    }
    if (r.dt != dt && !cfg.snapshot_t.empty()) {
      const std::vector<long long> req =
          requested_snapshot_steps(cfg, r.dt, fmt::format("member {} ({}): ", m.index, m.name()));
      r.steps = *std::max_element(req.begin(), req.end());
      r.snapshot_steps = resolve_snapshot_steps(req, r.steps);
      if (r.snapshot_steps.size() != snapshot_steps.size())
        throw UsageError(
            fmt::format("{}: member {} ({}) with dt = {:.6g} has {} distinct snapshot steps, the study "
                        "{}: two snapshot times fall on one of its steps; space the times further",
                        snapshots_where(cfg), m.index, m.name(), r.dt, r.snapshot_steps.size(), snapshot_steps.size()));
    }
    runs.push_back(std::move(r));
  }
  return runs;
}

RunIdentity member_run_identity(const TetMesh& mesh, const Normalization& norm, const MemberRun& r, const Member& m) {
  return run_identity(mesh, norm, r.sim, m.a, m.b, r.steps, r.snapshot_steps, false);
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

void record_member_hashes(h5::StudySummaryRecord& summary, const std::vector<Member>& members,
                          const std::vector<fs::path>& results, const std::vector<fs::path>& analyses) {
  const auto hash_of = [](const fs::path& p) { return h5::read_run_hash(h5::File::open_read(p)).value_or(""); };
  summary.member_run_hashes.clear();
  summary.member_analysis_hashes.clear();
  for (size_t i = 0; i < members.size(); ++i) {
    summary.member_run_hashes.emplace_back(members[i].name(), hash_of(results[i]));
    summary.member_analysis_hashes.emplace_back(members[i].name(), hash_of(analyses[i]));
  }
}

}  // namespace cf
