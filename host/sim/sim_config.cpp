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
#include "host/sim/run_identity.hpp"

namespace cf {

namespace {

// LabelTable: a TOML table { <integer label> = <number>, ... } (std::map<long long, double>);
// IntList: a TOML array of integers (std::vector<long long>).
enum class Kind { Real, Bool, Int, String, LabelTable, IntList };

struct Entry {
  std::string section, key;
  Kind kind;
  std::function<void*(SimConfig&)> field;  // real_t*, bool*, index_t*, map*, vector*, or nullptr for strings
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
// The regional-growth keys are recorded only when they act: a run without maps records the
// keys it always had.
bool has_maps(const SimConfig& c) { return c.maps.any(); }
bool has_alpha_map(const SimConfig& c) { return c.maps.alpha.set(); }
bool has_alpha_labels(const SimConfig& c) { return !c.maps.alpha.labels.empty(); }
bool has_h_map(const SimConfig& c) { return c.maps.H.set(); }
bool has_h_labels(const SimConfig& c) { return !c.maps.H.labels.empty(); }
bool has_mask(const SimConfig& c) { return !c.maps.mask.empty(); }
bool has_mask_labels(const SimConfig& c) { return !c.maps.mask_labels.empty(); }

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
    // Regional growth maps (host/sim/growth_maps.hpp). Paths in a config file are relative to
    // its folder (resolve_map_paths); from --set, to the working directory.
    auto P = [&](const char* k, std::string GrowthMapsConfig::*sp, bool (*rec)(const SimConfig&)) {
      v.push_back({"growth", k, Kind::String, nullptr, [sp](const SimConfig& c) { return c.maps.*sp; },
                   [sp](SimConfig& c, const std::string& x) {
                     c.maps.*sp = x;
                     return true;
                   },
                   "a file path", rec});
    };
    auto M = [&](const char* k, GrowthMapSource GrowthMapsConfig::*src, bool (*rec)(const SimConfig&),
                 bool (*rec_labels)(const SimConfig&), const std::string& labels_key) {
      v.push_back({"growth", k, Kind::String, nullptr, [src](const SimConfig& c) { return (c.maps.*src).path; },
                   [src](SimConfig& c, const std::string& x) {
                     (c.maps.*src).path = x;
                     return true;
                   },
                   "a file path", rec});
      v.push_back({"growth", labels_key, Kind::LabelTable,
                   [src](SimConfig& c) -> void* { return &(c.maps.*src).labels; }, nullptr, nullptr, "", rec_labels});
    };
    M("alpha_map", &GrowthMapsConfig::alpha, has_alpha_map, has_alpha_labels, "alpha_map_labels");
    M("H_map", &GrowthMapsConfig::H, has_h_map, has_h_labels, "H_map_labels");
    R("growth", "map_smoothing_radius", [](SimConfig& c) { return &c.maps.smoothing_radius; });
    v.back().recorded = has_maps;
    v.push_back({"growth", "map_vertex_order", Kind::String, nullptr,
                 [](const SimConfig& c) { return std::string(map_vertex_order_name(c.maps.order)); },
                 [](SimConfig& c, const std::string& x) { return parse_map_vertex_order(x, &c.maps.order); },
                 "input, result", has_maps});
    P("no_growth_mask", &GrowthMapsConfig::mask, has_mask);
    v.push_back({"growth", "no_growth_mask_labels", Kind::IntList,
                 [](SimConfig& c) -> void* { return &c.maps.mask_labels; }, nullptr, nullptr, "", has_mask_labels});
    R("growth", "no_growth_mask_threshold", [](SimConfig& c) { return &c.maps.mask_threshold; });
    v.back().recorded = has_mask;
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
  if (!(c.maps.smoothing_radius >= 0)) bad("growth.map_smoothing_radius must be >= 0 (0: no smoothing)");
  if (!c.maps.alpha.labels.empty() && !c.maps.alpha.set())
    bad("growth.alpha_map_labels is given without growth.alpha_map (the label file it applies to)");
  if (!c.maps.H.labels.empty() && !c.maps.H.set())
    bad("growth.H_map_labels is given without growth.H_map (the label file it applies to)");
  if (!c.maps.mask_labels.empty() && c.maps.mask.empty())
    bad("growth.no_growth_mask_labels is given without growth.no_growth_mask (the label file it applies to)");
  for (const auto& [label, m] : c.maps.alpha.labels)
    if (!(m >= 0)) bad(fmt::format("growth.alpha_map_labels: label {} has multiplier {}; it must be >= 0", label, m));
  for (const auto& [label, m] : c.maps.H.labels)
    if (!(m > 0)) bad(fmt::format("growth.H_map_labels: label {} has multiplier {}; it must be > 0", label, m));
  if (!(c.core.r_out > c.core.r_in)) bad("core.r_out must be > core.r_in");
  if (!(c.solver.contact.hs_factor > c.solver.contact.hc_factor && c.solver.contact.hc_factor > 0))
    bad("contact.hs_factor must be > contact.hc_factor > 0");
  if (c.solver.contact.kc_factor < 0) bad("contact.kc_factor must be >= 0");
  if (!(c.runaway_cells_per_step > 0)) bad("solver.runaway_cells_per_step must be > 0");
  if (c.solver.block_size <= 0) bad("solver.block_size must be > 0");
}

// A LabelTable or IntList value from its TOML node; returns "" or what the value must be.
std::string set_composite(const Entry& e, const toml::node& val, SimConfig& cfg) {
  if (e.kind == Kind::LabelTable) {
    const toml::table* t = val.as_table();
    if (!t) return "a table of integer labels to multipliers, e.g. { 1 = 2.0, 2 = 0.5 }";
    std::map<long long, double> out;
    for (const auto& [k, x] : *t) {
      const std::string key(k.str());
      long long label = 0;
      const auto r = std::from_chars(key.data(), key.data() + key.size(), label);
      if (r.ec != std::errc() || r.ptr != key.data() + key.size())
        return "a table whose keys are integer labels ('" + key + "' is not an integer)";
      const auto d = x.value<double>();
      if (!d || !std::isfinite(*d)) return "a table whose values are finite numbers (label " + key + ")";
      out[label] = *d;
    }
    *static_cast<std::map<long long, double>*>(e.field(cfg)) = std::move(out);
    return {};
  }
  const toml::array* a = val.as_array();
  if (!a) return "an array of integers, e.g. [0, 5]";
  std::vector<long long> out;
  for (const auto& x : *a) {
    const auto i = x.as_integer();
    if (!i) return "an array of integers";
    out.push_back(i->get());
  }
  *static_cast<std::vector<long long>*>(e.field(cfg)) = std::move(out);
  return {};
}

// Map paths given in a config FILE are relative to that file's folder; stored absolute, so the
// resolved config names the same file from any working directory.
void resolve_map_paths(const toml::table& root, const std::string& source, SimConfig& cfg) {
  const toml::table* g = root["growth"].as_table();
  if (!g) return;
  std::error_code ec;
  const bool from_file = std::filesystem::is_regular_file(source, ec);
  const std::filesystem::path dir = from_file ? std::filesystem::path(source).parent_path() : std::filesystem::path();
  auto fix = [&](const char* key, std::string& p) {
    if (!g->contains(key) || p.empty()) return;
    std::filesystem::path q(p);
    if (q.is_relative()) q = dir / q;
    p = std::filesystem::absolute(q, ec).lexically_normal().string();
    if (ec) p = q.lexically_normal().string();
  };
  fix("alpha_map", cfg.maps.alpha.path);
  fix("H_map", cfg.maps.H.path);
  fix("no_growth_mask", cfg.maps.mask);
}

void absolute_map_paths(SimConfig& cfg) {
  for (std::string* p : {&cfg.maps.alpha.path, &cfg.maps.H.path, &cfg.maps.mask}) {
    if (p->empty() || std::filesystem::path(*p).is_absolute()) continue;
    std::error_code ec;
    const std::filesystem::path q = std::filesystem::absolute(*p, ec);
    if (!ec) *p = q.lexically_normal().string();
  }
}

std::string label_table_toml(const std::map<long long, double>& m) {
  std::string s = "{";
  for (const auto& [k, x] : m) s += fmt::format("{} {} = {}", s.size() > 1 ? "," : "", k, x);
  return s + " }";
}

std::string int_list_toml(const std::vector<long long>& v) {
  std::string s = "[";
  for (size_t k = 0; k < v.size(); ++k) s += fmt::format("{}{}", k ? ", " : "", v[k]);
  return s + "]";
}

// TOML string with the characters a path may hold escaped (basic string).
std::string toml_quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\')
      out += '\\', out += c;
    else if (static_cast<unsigned char>(c) < 0x20)
      out += fmt::format("\\u{:04x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
    else
      out += c;
  }
  return out + "\"";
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
        case Kind::LabelTable:
        case Kind::IntList:
          if (std::string why = set_composite(*e, val, cfg); !why.empty()) type_error(why.c_str());
          break;
      }
    }
  }
  resolve_map_paths(root, source, cfg);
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
      absolute_map_paths(cfg);  // --set paths are relative to the working directory
      break;
    case Kind::LabelTable:
    case Kind::IntList: {
      toml::table t;
      try {
        const std::string text = "v = " + value;
        t = toml::parse(std::string_view(text), std::string_view("--set"));
      } catch (const toml::parse_error&) {
        bad(e->kind == Kind::LabelTable ? "a TOML inline table, e.g. {1=2.0,2=0.5}" : "a TOML array, e.g. [0,5]");
      }
      const toml::node* node = t.get("v");
      if (!node) bad("a single TOML value");
      if (std::string why = set_composite(*e, *node, cfg); !why.empty()) bad(why.c_str());
      break;
    }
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
        out += fmt::format("{} = {}\n", e.key, toml_quoted(e.get_str(c)));
        break;
      case Kind::LabelTable:
        out +=
            fmt::format("{} = {}\n", e.key, label_table_toml(*static_cast<std::map<long long, double>*>(e.field(c))));
        break;
      case Kind::IntList:
        out += fmt::format("{} = {}\n", e.key, int_list_toml(*static_cast<std::vector<long long>*>(e.field(c))));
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
      case Kind::LabelTable: {
        nlohmann::ordered_json t = nlohmann::ordered_json::object();
        for (const auto& [k, x] : *static_cast<std::map<long long, double>*>(e.field(c))) t[std::to_string(k)] = x;
        j[e.section][e.key] = t;
        break;
      }
      case Kind::IntList:
        j[e.section][e.key] = *static_cast<std::vector<long long>*>(e.field(c));
        break;
    }
  }
  j["derived"]["dt"] = c.solver.time_step();
  // The content of every map file, so the run identity (host/sim/run_identity.hpp) tells an
  // edited map from the one a checkpoint was computed with.
  auto digest = [&](const char* key, const std::string& path) {
    if (path.empty()) return;
    std::string d;
    try {
      const std::string bytes = read_input_file(path, "growth map");
      d = fnv1a64_hex(bytes.data(), bytes.size());
    } catch (const Error&) {
      d = "unreadable";
    }
    j["derived"][std::string(key) + "_digest"] = d;
  };
  digest("alpha_map", c.maps.alpha.path);
  digest("H_map", c.maps.H.path);
  digest("no_growth_mask", c.maps.mask);
  return j.dump(2);
}

}  // namespace cf
