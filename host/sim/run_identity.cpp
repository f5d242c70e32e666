#include "host/sim/run_identity.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>

#include "cortexfold/version.hpp"
#include "host/core/error.hpp"
#include "host/sim/sim_config.hpp"

namespace cf {

namespace {

constexpr std::uint64_t kFnvOffset = 1469598103934665603ULL, kFnvPrime = 1099511628211ULL;

std::uint64_t fnv1a64(const void* data, std::size_t bytes, std::uint64_t h = kFnvOffset) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) {
    h ^= p[i];
    h *= kFnvPrime;
  }
  return h;
}

// Arrays (meshes of 10^6-10^7 elements, hashed once per member check): FNV-1a over 64-bit words
// (native byte order), the tail bytewise, then the length.
std::uint64_t fnv1a64_words(const void* data, std::size_t bytes) {
  std::uint64_t h = kFnvOffset;
  const auto* p = static_cast<const unsigned char*>(data);
  std::size_t i = 0;
  for (; i + 8 <= bytes; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, p + i, 8);
    h ^= w;
    h *= kFnvPrime;
  }
  h = fnv1a64(p + i, bytes - i, h);
  const std::uint64_t n = bytes;
  return fnv1a64(&n, sizeof n, h);
}

template <class Vec>
std::string digest(const Vec& v) {
  return fnv1a64_hex(v.data(), v.size() * sizeof(*v.data()));
}

}  // namespace

std::string fnv1a64_hex(const void* data, std::size_t bytes) {
  return fmt::format("{:016x}", fnv1a64_words(data, bytes));
}

std::string RunIdentity::hash() const {
  std::uint64_t h = kFnvOffset;
  for (const auto& [k, v] : entries) {
    const std::string line = k + "=" + v + "\n";
    h = fnv1a64(line.data(), line.size(), h);
  }
  return fmt::format("{:016x}", h);
}

std::string RunIdentity::to_json() const {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& [k, v] : entries) j[k] = v;
  return j.dump();
}

RunIdentity RunIdentity::from_json(const std::string& json, const std::string& source) {
  RunIdentity id;
  nlohmann::ordered_json j;
  try {
    j = nlohmann::ordered_json::parse(json);
  } catch (const nlohmann::json::exception& e) {
    throw DataError("h5-schema", source + ": attribute run_identity is not JSON (" + e.what() + ")");
  }
  if (!j.is_object()) throw DataError("h5-schema", source + ": attribute run_identity is not a JSON object");
  for (const auto& [k, v] : j.items()) {
    if (!v.is_string())
      throw DataError("h5-schema", source + ": attribute run_identity: the value of '" + k + "' is not a string");
    id.entries.emplace_back(k, v.get<std::string>());
  }
  return id;
}

h5::RunIdentityRecord RunIdentity::record() const { return {hash(), to_json()}; }

const std::string* RunIdentity::find(const std::string& key) const {
  for (const auto& [k, v] : entries)
    if (k == key) return &v;
  return nullptr;
}

RunIdentity run_identity(const RunSpec& spec) {
  return run_identity(spec.mesh, spec.norm, spec.cfg, spec.perturb_a, spec.perturb_b, spec.steps, spec.snapshot_steps,
                      spec.snapshot_nodes);
}

RunIdentity run_identity(const TetMesh& m, const Normalization& norm, const SimConfig& sim, double perturb_a,
                         double perturb_b, long long steps, const std::vector<long long>& snapshot_steps,
                         bool snapshot_nodes) {
  RunIdentity id;
  auto add = [&](std::string k, std::string v) { id.entries.emplace_back(std::move(k), std::move(v)); };
  add("code.version", kVersion);
  add("code.git_hash", kGitHash);
  add("mesh.num_nodes", std::to_string(m.num_nodes()));
  add("mesh.num_tets", std::to_string(m.num_tets()));
  add("mesh.nodes", fnv1a64_hex(m.nodes.data(), static_cast<std::size_t>(m.nodes.size()) * sizeof(real_t)));
  add("mesh.tets", fnv1a64_hex(m.tets.data(), static_cast<std::size_t>(m.tets.size()) * sizeof(index_t)));
  add("mesh.tet_domain", digest(m.tet_domain));
  add("mesh.input_ids", digest(m.node_input_id) + "," + digest(m.tet_input_id));
  add("mesh.normalization", fmt::format("{},{},{},{}", norm.center.x(), norm.center.y(), norm.center.z(), norm.scale));
  const auto cfg = nlohmann::ordered_json::parse(sim_config_to_json(sim));
  for (const auto& [section, keys] : cfg.items())
    for (const auto& [key, value] : keys.items()) add("config." + section + "." + key, value.dump());
  add("perturbation.a", fmt::format("{}", perturb_a));
  add("perturbation.b", fmt::format("{}", perturb_b));
  add("run.steps", std::to_string(steps));
  add("run.snapshot_steps", fmt::format("{}", fmt::join(resolve_snapshot_steps(snapshot_steps, steps), ",")));
  add("run.snapshot_nodes", snapshot_nodes ? "true" : "false");
  if (sim.solver.scatter == ScatterVariant::ThreadBuffers) add("run.threads", std::to_string(omp_get_max_threads()));
  return id;
}

std::string describe_identity_difference(const RunIdentity& stored, const RunIdentity& current,
                                         const std::string& stored_name, const std::string& current_name) {
  std::vector<std::string> parts;
  auto shown = [](const std::string& v) { return v.size() > 80 ? v.substr(0, 77) + "..." : v; };
  for (const auto& [k, v] : stored.entries) {
    const std::string* c = current.find(k);
    if (!c)
      parts.push_back(fmt::format("{} ({} in {}, absent in {})", k, shown(v), stored_name, current_name));
    else if (*c != v)
      parts.push_back(fmt::format("{} ({} in {}, {} in {})", k, shown(v), stored_name, shown(*c), current_name));
  }
  for (const auto& [k, v] : current.entries)
    if (!stored.find(k))
      parts.push_back(fmt::format("{} (absent in {}, {} in {})", k, stored_name, shown(v), current_name));
  return fmt::format("{}", fmt::join(parts, ", "));
}

std::optional<RunIdentity> stored_run_identity(const h5::File& f) {
  const std::optional<h5::RunIdentityRecord> rec = h5::read_run_identity(f);
  if (!rec) return std::nullopt;
  const std::string src = f.path().string();
  RunIdentity id = RunIdentity::from_json(rec->json, src);
  if (id.hash() != rec->hash)
    throw DataError("h5-schema", src + ": attribute run_hash " + rec->hash + " does not match its run_identity (hash " +
                                     id.hash() + "); the file was edited");
  return id;
}

}  // namespace cf
