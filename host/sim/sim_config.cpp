#include "host/sim/sim_config.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "host/core/error.hpp"
#include "host/core/input_file.hpp"

namespace cf {

namespace {

enum class Kind { Real, Bool, Int, String };

struct Entry {
  std::string section, key;
  Kind kind;
  std::function<void*(SimConfig&)> field;  // real_t*, bool*, index_t*, or nullptr for strings
  // strings: get/set through these
  std::function<std::string(const SimConfig&)> get_str;
  std::function<bool(SimConfig&, const std::string&)> set_str;
  std::string allowed;  // strings: the accepted values, for messages
  // when set: the key is written into the resolved config only if this returns true
  bool (*recorded)(const SimConfig&) = nullptr;
};

// The law keys are recorded only for a law other than the default neo-Hookean one: the
// resolved config of a neo-Hookean run lists the keys it always had.
bool non_default_law(const SimConfig& c) { return c.solver.law.kind != MaterialLaw::NeoHookean; }

const std::vector<Entry>& table() {
  static const std::vector<Entry> t = [] {
    std::vector<Entry> v;
    auto R = [&](const char* s, const char* k, std::function<real_t*(SimConfig&)> f) {
      v.push_back({s, k, Kind::Real, [f](SimConfig& c) -> void* { return f(c); }, nullptr, nullptr, ""});
    };
    auto B = [&](const char* s, const char* k, std::function<bool*(SimConfig&)> f) {
      v.push_back({s, k, Kind::Bool, [f](SimConfig& c) -> void* { return f(c); }, nullptr, nullptr, ""});
    };
    R("mechanics", "mu_gray", [](SimConfig& c) { return &c.solver.mu_gray; });
    R("mechanics", "mu_white", [](SimConfig& c) { return &c.solver.mu_white; });
    R("mechanics", "K", [](SimConfig& c) { return &c.solver.law.K; });
    R("mechanics", "eps", [](SimConfig& c) { return &c.solver.law.eps; });
    R("mechanics", "rho", [](SimConfig& c) { return &c.solver.rho; });
    R("mechanics", "gamma", [](SimConfig& c) { return &c.solver.gamma; });
    R("mechanics", "a", [](SimConfig& c) { return &c.solver.a; });
    R("mechanics", "dt_factor", [](SimConfig& c) { return &c.solver.dt_factor; });
    R("mechanics", "dt", [](SimConfig& c) { return &c.solver.dt; });
    v.push_back({"mechanics", "law", Kind::String, nullptr,
                 [](const SimConfig& c) { return std::string(material_law_name(c.solver.law.kind)); },
                 [](SimConfig& c, const std::string& s) { return parse_material_law(s, &c.solver.law.kind); },
                 "neo-hookean, mooney-rivlin", non_default_law});
    R("mechanics", "mr_beta", [](SimConfig& c) { return &c.solver.law.mr_beta; });
    v.back().recorded = non_default_law;
    B("growth", "enabled", [](SimConfig& c) { return &c.solver.growth.enabled; });
    R("growth", "alpha0", [](SimConfig& c) { return &c.solver.growth.alpha0; });
    R("growth", "alpha1", [](SimConfig& c) { return &c.solver.growth.alpha1; });
    R("growth", "H0", [](SimConfig& c) { return &c.solver.growth.H0; });
    R("growth", "H1", [](SimConfig& c) { return &c.solver.growth.H1; });
    R("growth", "sharpness", [](SimConfig& c) { return &c.solver.growth.sharpness; });
    v.push_back({"growth", "mode", Kind::String, nullptr,
                 [](const SimConfig& c) {
                   return std::string(c.solver.growth_mode == GrowthMode::Isotropic ? "isotropic" : "tangential");
                 },
                 [](SimConfig& c, const std::string& s) {
                   if (s == "tangential")
                     c.solver.growth_mode = GrowthMode::Tangential;
                   else if (s == "isotropic")
                     c.solver.growth_mode = GrowthMode::Isotropic;
                   else
                     return false;
                   return true;
                 },
                 "tangential, isotropic"});
    B("core", "enabled", [](SimConfig& c) { return &c.core.enabled; });
    R("core", "cx", [](SimConfig& c) { return &c.core.cx; });
    R("core", "sx", [](SimConfig& c) { return &c.core.sx; });
    R("core", "cz", [](SimConfig& c) { return &c.core.cz; });
    R("core", "r_in", [](SimConfig& c) { return &c.core.r_in; });
    R("core", "r_out", [](SimConfig& c) { return &c.core.r_out; });
    B("contact", "enabled", [](SimConfig& c) { return &c.solver.contact.enabled; });
    R("contact", "hs_factor", [](SimConfig& c) { return &c.solver.contact.hs_factor; });
    R("contact", "hc_factor", [](SimConfig& c) { return &c.solver.contact.hc_factor; });
    R("contact", "kc_factor", [](SimConfig& c) { return &c.solver.contact.kc_factor; });
    B("contact", "gate_by_core", [](SimConfig& c) { return &c.solver.contact.gate_by_core; });
    B("contact", "exclude_rest_pairs", [](SimConfig& c) { return &c.solver.contact.exclude_rest_pairs; });
    B("contact", "midplane", [](SimConfig& c) { return &c.solver.contact.midplane; });
    B("contact", "midplane_auto", [](SimConfig& c) { return &c.midplane_auto; });
    R("contact", "y_mid", [](SimConfig& c) { return &c.solver.contact.y_mid; });
    v.push_back({"solver", "scatter", Kind::String, nullptr,
                 [](const SimConfig& c) { return std::string(scatter_variant_name(c.solver.scatter)); },
                 [](SimConfig& c, const std::string& s) { return parse_scatter_variant(s, &c.solver.scatter); },
                 scatter_variant_names()});
    v.push_back({"solver", "block_size", Kind::Int, [](SimConfig& c) -> void* { return &c.solver.block_size; }, nullptr,
                 nullptr, ""});
    B("solver", "exact_depth", [](SimConfig& c) { return &c.exact_depth; });
    R("solver", "runaway_cells_per_step", [](SimConfig& c) { return &c.runaway_cells_per_step; });
    B("solver", "allow_avx512", [](SimConfig& c) { return &c.solver.allow_avx512; });
    return v;
  }();
  return t;
}

const Entry* find_entry(const std::string& section, const std::string& key) {
  for (const auto& e : table())
    if (e.section == section && e.key == key) return &e;
  return nullptr;
}

std::string known_keys_hint(const std::string& section) {
  std::string s;
  for (const auto& e : table())
    if (e.section == section) s += (s.empty() ? "" : ", ") + e.key;
  if (s.empty())
    for (const auto& e : table())
      if (s.find(e.section) == std::string::npos) s += (s.empty() ? "" : ", ") + e.section;
  return s;
}

void validate(const SimConfig& c, const std::string& source) {
  auto bad = [&](const std::string& what) { throw UsageError(source + ": " + what); };
  if (!(c.solver.mu_gray > 0)) bad("mechanics.mu_gray must be > 0");
  if (!(c.solver.mu_white > 0)) bad("mechanics.mu_white must be > 0");
  if (!(c.solver.rho > 0)) bad("mechanics.rho must be > 0");
  if (!(c.solver.law.K > 0)) bad("mechanics.K must be > 0");
  if (!(c.solver.law.eps > 0 && c.solver.law.eps < 1)) bad("mechanics.eps must be in (0, 1)");
  if (!(c.solver.law.mr_beta >= 0 && c.solver.law.mr_beta <= 1)) bad("mechanics.mr_beta must be in [0, 1]");
  if (c.solver.a < 0) bad("mechanics.a must be >= 0 (0: estimate from the mesh)");
  if (!(c.solver.dt_factor > 0)) bad("mechanics.dt_factor must be > 0");
  if (c.solver.dt < 0) bad("mechanics.dt must be >= 0 (0: use the formula)");
  if (c.solver.gamma < 0) bad("mechanics.gamma must be >= 0");
  if (!(c.solver.growth.H0 > 0)) bad("growth.H0 must be > 0");
  if (!(c.core.r_out > c.core.r_in)) bad("core.r_out must be > core.r_in");
  if (!(c.solver.contact.hs_factor > c.solver.contact.hc_factor && c.solver.contact.hc_factor > 0))
    bad("contact.hs_factor must be > contact.hc_factor > 0");
  if (c.solver.contact.kc_factor < 0) bad("contact.kc_factor must be >= 0");
  if (!(c.runaway_cells_per_step > 0)) bad("solver.runaway_cells_per_step must be > 0");
  if (c.solver.block_size <= 0) bad("solver.block_size must be > 0");
}

}  // namespace

std::vector<std::string> sim_config_keys() {
  std::vector<std::string> k;
  for (const auto& e : table()) k.push_back(e.section + "." + e.key);
  return k;
}

void apply_toml_text(const std::string& text, const std::string& source, SimConfig& cfg) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw UsageError(fmt::format("{}:{}: {}", source, e.source().begin.line, std::string(e.description())));
  }
  apply_toml_table(root, source, cfg, {});
}

void apply_toml_table(const toml::table& root, const std::string& source, SimConfig& cfg,
                      const std::vector<std::string>& skip_sections) {
  for (const auto& [sk, node] : root) {
    const std::string section(sk.str());
    if (std::find(skip_sections.begin(), skip_sections.end(), section) != skip_sections.end()) continue;
    const long sline = static_cast<long>(node.source().begin.line);
    const toml::table* tab = node.as_table();
    bool known = false;
    for (const auto& e : table()) known |= e.section == section;
    if (known && !tab)
      throw UsageError(fmt::format("{}:{}: '{}' must be a section [{}] with key = value lines under it", source, sline,
                                   section, section));
    if (!tab)
      throw UsageError(fmt::format("{}:{}: key '{}' is outside any [section]; put it under its section (sections: {})",
                                   source, sline, section, known_keys_hint("")));
    if (!known)
      throw UsageError(
          fmt::format("{}:{}: unknown section '{}' (known: {})", source, sline, section, known_keys_hint("")));
    for (const auto& [kk, val] : *tab) {
      const std::string key(kk.str());
      const long line = static_cast<long>(val.source().begin.line);
      const Entry* e = find_entry(section, key);
      if (!e)
        throw UsageError(fmt::format("{}:{}: unknown key '{}.{}' (known in [{}]: {})", source, line, section, key,
                                     section, known_keys_hint(section)));
      auto type_error = [&](const char* want) {
        throw UsageError(fmt::format("{}:{}: '{}.{}' must be {}", source, line, section, key, want));
      };
      switch (e->kind) {
        case Kind::Real:
          if (auto d = val.value<double>(); d && std::isfinite(*d))
            *static_cast<real_t*>(e->field(cfg)) = *d;
          else
            type_error(d ? "a finite number" : "a number");
          break;
        case Kind::Bool:
          if (auto b = val.as_boolean())
            *static_cast<bool*>(e->field(cfg)) = b->get();
          else
            type_error("true or false");
          break;
        case Kind::Int:
          if (auto i = val.as_integer(); i && i->get() >= INT32_MIN && i->get() <= INT32_MAX)
            *static_cast<index_t*>(e->field(cfg)) = static_cast<index_t>(i->get());
          else
            type_error(i ? "an integer in the 32-bit range" : "an integer");
          break;
        case Kind::String:
          if (auto s = val.as_string()) {
            if (!e->set_str(cfg, s->get())) type_error(("one of " + e->allowed + ", not '" + s->get() + "'").c_str());
          } else {
            type_error("a string");
          }
          break;
      }
    }
  }
  validate(cfg, source);
}

std::string apply_toml_config(const std::string& path, SimConfig& cfg) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw IoError("config file " + path + " is a folder, expected a TOML file");
  check_input_file(path, "config file");
  std::ifstream in(path);
  if (!in) throw IoError("cannot read config file " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  apply_toml_text(text, path, cfg);
  return text;
}

void apply_config_assignment(const std::string& a, SimConfig& cfg) {
  const auto eq = a.find('=');
  const auto dot = a.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq)
    throw UsageError("--set '" + a + "': expected section.key=value, e.g. growth.alpha1=1.85");
  const std::string section = a.substr(0, dot), key = a.substr(dot + 1, eq - dot - 1), value = a.substr(eq + 1);
  const Entry* e = find_entry(section, key);
  if (!e)
    throw UsageError("--set: unknown key '" + section + "." + key + "' (known in [" + section +
                     "]: " + known_keys_hint(section) + ")");
  auto bad = [&](const char* want) {
    throw UsageError("--set " + a + ": " + section + "." + key + " must be " + want);
  };
  switch (e->kind) {
    case Kind::Real: {
      double d = 0;
      auto r = std::from_chars(value.data(), value.data() + value.size(), d);
      if (r.ec != std::errc() || r.ptr != value.data() + value.size()) bad("a number");
      if (!std::isfinite(d)) bad("a finite number");
      *static_cast<real_t*>(e->field(cfg)) = d;
      break;
    }
    case Kind::Bool:
      if (value == "true" || value == "1")
        *static_cast<bool*>(e->field(cfg)) = true;
      else if (value == "false" || value == "0")
        *static_cast<bool*>(e->field(cfg)) = false;
      else
        bad("true or false");
      break;
    case Kind::Int: {
      int i = 0;
      auto r = std::from_chars(value.data(), value.data() + value.size(), i);
      if (r.ec != std::errc() || r.ptr != value.data() + value.size()) bad("an integer");
      *static_cast<index_t*>(e->field(cfg)) = i;
      break;
    }
    case Kind::String:
      if (!e->set_str(cfg, value)) bad(("one of " + e->allowed).c_str());
      break;
  }
  validate(cfg, "--set " + a);
}

std::string sim_config_to_toml(const SimConfig& c0) {
  SimConfig c = c0;
  std::string out, cur;
  for (const auto& e : table()) {
    if (e.recorded && !e.recorded(c)) continue;
    if (e.section != cur) {
      out += (out.empty() ? "" : "\n") + fmt::format("[{}]\n", e.section);
      cur = e.section;
    }
    switch (e.kind) {
      case Kind::Real:
        out += fmt::format("{} = {}\n", e.key, *static_cast<real_t*>(e.field(c)));
        break;
      case Kind::Bool:
        out += fmt::format("{} = {}\n", e.key, *static_cast<bool*>(e.field(c)) ? "true" : "false");
        break;
      case Kind::Int:
        out += fmt::format("{} = {}\n", e.key, *static_cast<index_t*>(e.field(c)));
        break;
      case Kind::String:
        out += fmt::format("{} = \"{}\"\n", e.key, e.get_str(c));
        break;
    }
  }
  return out;
}

std::string sim_config_to_json(const SimConfig& c0) {
  SimConfig c = c0;
  nlohmann::ordered_json j;
  for (const auto& e : table()) {
    if (e.recorded && !e.recorded(c)) continue;
    switch (e.kind) {
      case Kind::Real:
        j[e.section][e.key] = *static_cast<real_t*>(e.field(c));
        break;
      case Kind::Bool:
        j[e.section][e.key] = *static_cast<bool*>(e.field(c));
        break;
      case Kind::Int:
        j[e.section][e.key] = *static_cast<index_t*>(e.field(c));
        break;
      case Kind::String:
        j[e.section][e.key] = e.get_str(c);
        break;
    }
  }
  j["derived"]["dt"] = c.solver.time_step();
  return j.dump(2);
}

}  // namespace cf
