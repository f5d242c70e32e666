#include "host/study/study_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "host/core/error.hpp"
#include "host/core/input_file.hpp"
#include "host/core/toml_reader.hpp"
#include "host/study/slurm.hpp"

namespace cf {
namespace fs = std::filesystem;

const char* default_study_toml() {
  // The embedded default: a brain-proportioned ellipsoid (semi-axes 1 : 0.8 : 0.65 in
  // normalised units), graded so the cortex is resolved only where it grows (surface edges
  // 0.028 ~ H/1.5 within 3H = 0.126 of the surface, 0.1 in the core; ~190k tets), meshed with
  // gmsh's Delaunay (deterministic), a 3 x 3 grid a, b in {0.9, 1, 1.1}, snapshots at the
  // model times of the paper's steps 500, 9000, 22000 (t = 0.0112, 0.2012, 0.4919 with the
  // seed code's dt), the seed authors' model parameters with the mesh spacing a estimated
  // from the mesh.
  return R"(# cortexfold embedded default study (`cortexfold study` with no config)
[study]
name = "default-ellipsoid"
out = "out"

[mesh.generate]
axes = [1.0, 0.8, 0.65]
size = 0.028
graded = true
core_size = 0.1
fine_depth = 0.126
grade_width = 0.18
algorithm = "delaunay"

[grid]
a = [0.9, 1.1, 0.1]
b = [0.9, 1.1, 0.1]

[snapshots]
t = [0.0112, 0.2012, 0.4919]

[analysis]
textures = ["A1", "A2"]
)";
}

namespace {

const std::vector<std::string> kStudySections = {"study", "mesh", "grid", "snapshots", "analysis", "parallel", "slurm"};

AxisRange read_axis(StrictTable& g, const std::string& key) {
  std::vector<double> v;
  g.get(key, v, [](double x) { return x > 0 && std::isfinite(x) ? "" : "must be > 0"; });
  std::vector<double> vals;
  g.get(key + "_values", vals, [](double x) { return x > 0 && std::isfinite(x) ? "" : "must be > 0"; });
  if (!v.empty() && !vals.empty())
    throw UsageError(g.where(key) + ": give " + key + " or " + key + "_values, not both");
  AxisRange r;
  if (!vals.empty()) {
    r = AxisRange{vals};
  } else if (v.empty()) {
    r = AxisRange::from_range(0.9, 1.1, 0.02);  // the paper's grid
  } else {
    if (v.size() != 3) throw UsageError(g.where(key) + ": expected [start, stop, step]");
    try {
      r = AxisRange::from_range(v[0], v[1], v[2]);
    } catch (const UsageError& e) {
      throw UsageError(g.where(key) + ": " + e.what());
    }
  }
  const std::string used = vals.empty() ? key : key + "_values";
  for (double x : r.values)
    if (x < kGridMin || x > kGridMax)
      throw UsageError(
          fmt::format("{}: {:.6g} is outside [{:g}, {:g}]: M_ab = diag(a, b, 1/(ab)) scales the mesh "
                      "axes, and the study compares small perturbations of the reference (the paper: "
                      "0.9 to 1.1)",
                      g.where(used), x, kGridMin, kGridMax));
  return r;
}

// 1/(ab), the third axis of M_ab, within the same bounds as a and b (UsageError naming both keys).
void check_third_axis(StrictTable& grid, const StudyGrid& g) {
  for (const Member& m : g.members()) {
    const double c = 1.0 / (m.a * m.b);
    if (c < kGridMin || c > kGridMax)
      throw UsageError(
          fmt::format("{} and grid.{}: the member a = {:g}, b = {:g} scales the third axis by 1/(ab) = "
                      "{:.6g}, outside [{:g}, {:g}]; narrow the grid",
                      grid.where(grid.has("a_values") ? "a_values" : "a"), grid.has("b_values") ? "b_values" : "b", m.a,
                      m.b, c, kGridMin, kGridMax));
  }
}

// One reader per study section, in the order the sections are read (so the first error in
// the file order of the checks is the one reported).
void read_study_section(StrictTable& top, StudyConfig& c) {
  StrictTable st = top.sub("study");
  st.get("name", c.name);
  std::string out = c.out_dir.string();
  st.get("out", out);
  if (out.empty())
    throw UsageError(st.where("out") + ": must not be empty (the folder of the members, summary and figures)");
  c.out_dir = out;
  st.finish();
}

void read_mesh_section(StrictTable& top, StudyConfig& c, const fs::path& base_dir) {
  StrictTable mesh = top.sub("mesh");
  mesh.get("path", c.mesh_path);
  if (!c.mesh_path.empty() && fs::path(c.mesh_path).is_relative()) c.mesh_path = (base_dir / c.mesh_path).string();
  if (mesh.has("generate")) {
    if (!c.mesh_path.empty())
      throw UsageError(mesh.where("generate") + ": give mesh.path or [mesh.generate], not both");
    StrictTable g = mesh.sub("generate");
    EllipsoidSpec e;
    std::vector<double> axes{1, 0.8, 0.65};
    auto positive = [](double x) { return x > 0 && std::isfinite(x) ? "" : "must be > 0"; };
    g.get("axes", axes, positive);
    if (axes.size() != 3) throw UsageError(g.where("axes") + ": expected three semi-axes [a, b, c]");
    e.a = axes[0];
    e.b = axes[1];
    e.c = axes[2];
    g.get("size", e.h, positive);
    bool graded = false;
    g.get("graded", graded);
    double core = 0, depth = 0, width = 0;
    g.get("core_size", core, positive);
    g.get("fine_depth", depth, positive);
    g.get("grade_width", width, positive);
    if (graded) {
      e.h_core = core > 0 ? core : 4 * e.h;
      e.fine_depth = depth > 0 ? depth : 4.5 * e.h;
      e.grade_width = width > 0 ? width : 2.5 * (e.h_core - e.h);
    }
    std::string alg = "delaunay";
    g.get("algorithm", alg, {"delaunay", "hxt"});
    e.algorithm3d = alg == "hxt" ? 10 : 1;
    g.finish();
    check_ellipsoid_spec(e);
    c.generate = e;
  }
  mesh.finish();
  if (!c.mesh_path.empty()) c.mesh_path_where = mesh.where("path");  // checked by run_study
  if (c.mesh_path.empty() && !c.generate)
    throw UsageError(c.source + ": [mesh] needs path = \"...\" or [mesh.generate]");
}

void read_ab_grid(StrictTable& grid, StudyConfig& c) {
  for (const char* k : {"combine", "reference"})
    if (grid.has(k))
      throw UsageError(grid.where(k) +
                       ": needs the axes as [[grid.axis]] tables (with grid.a / grid.b the grid is "
                       "the product of a and b and the reference a = b = 1)");
  c.grid.a = read_axis(grid, "a");
  c.grid.b = read_axis(grid, "b");
  try {
    c.grid.reference_index();  // the grid must hold (1, 1)
  } catch (const UsageError& e) {
    auto has_one = [](const AxisRange& r) {
      return std::any_of(r.values.begin(), r.values.end(), [](double v) { return std::abs(v - 1) < 1e-12; });
    };
    const std::string axis = has_one(c.grid.a) ? "b" : "a";
    throw UsageError(grid.where(grid.has(axis + "_values") ? axis + "_values" : axis) + ": " + e.what());
  }
  check_third_axis(grid, c.grid);
}

// Levenshtein distance (insert, delete, substitute: cost 1 each), for "did you mean".
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      const bool same =
          std::tolower(static_cast<unsigned char>(a[i - 1])) == std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string closest_key(const std::string& word, const std::vector<std::string>& names) {
  std::string best;
  size_t best_d = std::string::npos;
  for (const std::string& n : names)
    if (const size_t d = edit_distance(word, n); d < best_d) {
      best_d = d;
      best = n;
    }
  return best;
}

// The base config's value of every number key of the model (section.key -> value, integer keys
// flagged): the default reference of a model-key axis and the check that a key is a number.
struct ModelNumber {
  double value = 0;
  bool integer = false;
};
std::map<std::string, ModelNumber> model_numbers(const SimConfig& sim) {
  // sim_config_to_json leaves out the Mooney-Rivlin keys of a neo-Hookean run; with the law
  // switched on a copy every key is listed (the law changes no other key's value).
  SimConfig all = sim;
  apply_config_assignment("mechanics.law=mooney-rivlin", all);
  std::map<std::string, ModelNumber> out;
  const auto j = nlohmann::json::parse(sim_config_to_json(all));
  for (const auto& [section, keys] : j.items()) {
    if (section == "derived") continue;
    for (const auto& [key, v] : keys.items())
      if (v.is_number_float() || v.is_number_integer())
        out[section + "." + key] = {v.get<double>(), v.is_number_integer()};
  }
  return out;
}

// One value of a model-key axis applied to `sim` (validated as simulate validates its config).
void apply_axis_value(SimConfig& sim, const std::string& key, double v) {
  apply_config_assignment(fmt::format("{}={}", key, v), sim);
}

GridAxis read_grid_axis(const toml::node& node, size_t i, const StudyConfig& c,
                        const std::map<std::string, ModelNumber>& numbers) {
  const std::string name = fmt::format("grid.axis[{}]", i);
  const toml::table* t = node.as_table();
  if (!t)
    throw UsageError(fmt::format("{}:{}: {}: expected a table [[grid.axis]] with key and values or range", c.source,
                                 node.source().begin.line, name));
  StrictTable ax(*t, c.source, name);
  GridAxis a;
  ax.get("key", a.key);
  if (a.key.empty())
    throw UsageError(
        ax.where(ax.has("key") ? "key" : "values") +
        (ax.has("key") ? ": must not be empty" : ": the axis needs key = \"section.key\", \"a\" or \"b\""));
  if (a.key == "perturbation.a") a.key = "a";
  if (a.key == "perturbation.b") a.key = "b";
  if (a.key == "perturbation" || a.key == "ab")
    throw UsageError(ax.where("key") +
                     ": the perturbation M_ab is two axes: key = \"a\" and key = \"b\" (combine = \"zip\" pairs "
                     "them value by value)");
  const bool perturbation = a.perturbation();
  const auto num = numbers.find(a.key);
  if (!perturbation && num == numbers.end()) {
    std::vector<std::string> keys = sim_config_keys();
    const bool known = std::find(keys.begin(), keys.end(), a.key) != keys.end();
    if (known)
      throw UsageError(
          fmt::format("{}: '{}' is not a number key (true/false or a name): a grid axis sweeps numbers; "
                      "run one study per setting",
                      ax.where("key"), a.key));
    std::vector<std::string> candidates;
    for (const auto& [k, v] : numbers) candidates.push_back(k);
    candidates.push_back("a");
    candidates.push_back("b");
    throw UsageError(
        fmt::format("{}: unknown key '{}'; did you mean '{}'? (an axis is a model key section.key as "
                    "simulate's config has it, or the perturbation \"a\" or \"b\")",
                    ax.where("key"), a.key, closest_key(a.key, candidates)));
  }
  std::vector<double> values, range;
  auto finite = [](double x) { return std::isfinite(x) ? "" : "must be finite"; };
  ax.get("values", values, finite);
  ax.get("range", range, finite);
  if (ax.has("values") == ax.has("range"))
    throw UsageError(ax.where(ax.has("values") ? "range" : "key") +
                     ": give the axis values = [v1, v2, ...] or range = [start, stop, step] (one of them)");
  const std::string vkey = ax.has("values") ? "values" : "range";
  if (ax.has("range")) {
    if (range.size() != 3) throw UsageError(ax.where("range") + ": expected [start, stop, step]");
    try {
      values = AxisRange::from_range(range[0], range[1], range[2], perturbation).values;
    } catch (const UsageError& e) {
      throw UsageError(ax.where("range") + ": " + e.what());
    }
  }
  if (values.empty()) throw UsageError(ax.where(vkey) + ": the axis has no values");
  for (size_t p = 0; p < values.size(); ++p)
    for (size_t q = 0; q < p; ++q)
      if (values[p] == values[q])
        throw UsageError(fmt::format("{}: {:g} appears twice (members would repeat)", ax.where(vkey), values[p]));
  ax.finish();
  for (double x : values) {
    if (perturbation) {
      if (x < kGridMin || x > kGridMax)
        throw UsageError(
            fmt::format("{}: {} = {:.6g} is outside [{:g}, {:g}]: M_ab = diag(a, b, 1/(ab)) scales the "
                        "mesh axes, and the study compares small perturbations of the reference",
                        ax.where(vkey), a.key, x, kGridMin, kGridMax));
      continue;
    }
    if (num->second.integer && x != std::round(x))
      throw UsageError(fmt::format("{}: {} is an integer key; {:g} is not an integer", ax.where(vkey), a.key, x));
    SimConfig probe = c.sim;
    try {
      apply_axis_value(probe, a.key, x);
    } catch (const UsageError& e) {
      throw UsageError(
          fmt::format("{}: {} = {} is refused by the model config ({})", ax.where(vkey), a.key, x, e.what()));
    }
  }
  a.values = std::move(values);
  return a;
}

// [grid.reference]: "section.key" = value (quoted, or as nested tables) for some axes.
void read_grid_reference(const toml::table& t, const std::string& prefix, const StudyConfig& c,
                         std::map<std::string, std::pair<double, std::string>>& out) {
  for (const auto& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    const std::string where = fmt::format("{}:{}: grid.reference.\"{}\"", c.source, v.source().begin.line, key);
    if (const toml::table* sub = v.as_table()) {
      read_grid_reference(*sub, key, c, out);
      continue;
    }
    const std::optional<double> d = v.value<double>();
    if (!d || !std::isfinite(*d)) throw UsageError(where + ": expected a number (the reference member's value)");
    out[key == "perturbation.a" ? "a" : key == "perturbation.b" ? "b" : key] = {*d, where};
  }
}

void read_axes_grid(StrictTable& grid, const toml::array& arr, const toml::table* reference, StudyConfig& c) {
  for (const char* k : {"a", "b", "a_values", "b_values"})
    if (grid.has(k))
      throw UsageError(grid.where(k) +
                       ": give the grid as [[grid.axis]] tables or as grid.a / grid.b, not both (an "
                       "axis key = \"a\" is the a of grid.a)");
  std::string combine = "product";
  grid.get("combine", combine, {"product", "zip"});
  c.grid.combine = combine == "zip" ? GridCombine::Zip : GridCombine::Product;
  const std::map<std::string, ModelNumber> numbers = model_numbers(c.sim);
  std::vector<int> lines;
  for (size_t i = 0; i < arr.size(); ++i) {
    GridAxis a = read_grid_axis(*arr.get(i), i, c, numbers);
    for (size_t j = 0; j < c.grid.axes.size(); ++j)
      if (c.grid.axes[j].key == a.key)
        throw UsageError(
            fmt::format("{}:{}: grid.axis[{}].key: '{}' is already the key of grid.axis[{}] (line {}); "
                        "give each key one axis",
                        c.source, arr.get(i)->source().begin.line, i, a.key, j, lines[j]));
    lines.push_back(static_cast<int>(arr.get(i)->source().begin.line));
    c.grid.axes.push_back(std::move(a));
  }
  if (c.grid.axes.empty()) throw UsageError(grid.where("axis") + ": the grid needs at least one [[grid.axis]]");
  if (c.grid.combine == GridCombine::Zip)
    for (size_t i = 1; i < c.grid.axes.size(); ++i)
      if (c.grid.axes[i].values.size() != c.grid.axes[0].values.size())
        throw UsageError(fmt::format(
            "{}:{}: grid.axis[{}] ({}) has {} values, grid.axis[0] ({}) {}: combine = \"zip\" pairs the axes value "
            "by value, so every axis needs the same number (or use combine = \"product\")",
            c.source, lines[i], i, c.grid.axes[i].key, c.grid.axes[i].values.size(), c.grid.axes[0].key,
            c.grid.axes[0].values.size()));
  double count = 1;
  for (size_t n : c.grid.shape()) count *= static_cast<double>(n);
  if (count > kMaxMembers)
    throw UsageError(fmt::format("{}: the grid has {:.0f} members, more than {}; narrow the axes", grid.where("axis"),
                                 count, kMaxMembers));
  // The reference member: [grid.reference], else the base config's values (a = b = 1).
  std::map<std::string, std::pair<double, std::string>> ref;
  if (reference) read_grid_reference(*reference, "", c, ref);
  for (const auto& entry : ref) {
    const std::string& key = entry.first;
    if (std::none_of(c.grid.axes.begin(), c.grid.axes.end(), [&](const GridAxis& a) { return a.key == key; }))
      throw UsageError(entry.second.second + ": '" + key +
                       "' is not an axis of the grid (the reference names axis values)");
  }
  for (const GridAxis& a : c.grid.axes) {
    const auto it = ref.find(a.key);
    c.grid.reference.push_back(it != ref.end() ? it->second.first : a.perturbation() ? 1.0 : numbers.at(a.key).value);
  }
  if (c.grid.is_ab()) {
    c.grid.a.values = c.grid.axes[0].values;
    c.grid.b.values = c.grid.axes[1].values;
  }
  try {
    c.grid.reference_index();
  } catch (const UsageError& e) {
    std::string given;
    for (const auto& [key, vw] : ref) given = vw.second;
    throw UsageError((given.empty() ? grid.where("axis") + " (the reference is the base config's values)" : given) +
                     ": " + e.what());
  }
  // Every member's model config must pass simulate's checks (keys checked together, e.g.
  // contact.hs_factor > contact.hc_factor), and M_ab stays within the bounds.
  for (const Member& m : c.grid.members()) {
    const double third = 1.0 / (m.a * m.b);
    if (third < kGridMin || third > kGridMax)
      throw UsageError(
          fmt::format("{}: member {} scales the third axis by 1/(ab) = {:.6g}, outside [{:g}, {:g}]; "
                      "narrow the a and b axes",
                      grid.where("axis"), m.name(), third, kGridMin, kGridMax));
    if (m.params.size() < 2) continue;  // one key: checked value by value above
    SimConfig probe = c.sim;
    try {
      for (const auto& [key, v] : m.params) apply_axis_value(probe, key, v);
    } catch (const UsageError& e) {
      throw UsageError(fmt::format("{}: member {}: the model config refuses its values together ({})",
                                   grid.where("axis"), m.name(), e.what()));
    }
  }
}

void read_grid_section(StrictTable& top, const toml::table& root, StudyConfig& c) {
  top.sub("grid");  // a [grid] that is not a table is refused here
  // [[grid.axis]] (an array of tables) and [grid.reference] (dotted model keys) are read from
  // the TOML tree itself, the rest of [grid] strictly. No table is copied: a copied toml::table
  // loses the source positions that every message names.
  const toml::table* g = root["grid"].as_table();
  const toml::node* axis = g ? g->get("axis") : nullptr;
  const toml::array* arr = axis ? axis->as_array() : nullptr;
  if (axis && !arr)
    throw UsageError(fmt::format("{}:{}: grid.axis: expected [[grid.axis]] tables (key = ..., values = [...])",
                                 c.source, axis->source().begin.line));
  const toml::node* refn = g ? g->get("reference") : nullptr;
  if (refn && !refn->as_table())
    throw UsageError(fmt::format("{}:{}: grid.reference: expected a table [grid.reference] of axis key = value",
                                 c.source, refn->source().begin.line));
  static const toml::table kEmpty;
  StrictTable grid(g ? *g : kEmpty, c.source, "grid");
  if (arr) {
    grid.skip("axis");
    grid.skip("reference");
    read_axes_grid(grid, *arr, refn ? refn->as_table() : nullptr, c);
  } else {
    read_ab_grid(grid, c);
  }
  grid.finish();
}

bool grid_has_axes(const toml::table& root) {
  const toml::table* g = root["grid"].as_table();
  return g && g->contains("axis");
}

void read_snapshots_section(StrictTable& top, StudyConfig& c) {
  StrictTable sn = top.sub("snapshots");
  sn.get("steps", c.snapshot_steps, [](long long s) { return s >= 0 ? "" : "must be >= 0"; });
  sn.get("t", c.snapshot_t, [](double t) { return t >= 0 && std::isfinite(t) ? "" : "must be >= 0"; });
  sn.finish();
  if (sn.has("steps")) c.snapshots_where = sn.where("steps");
  if (sn.has("t")) c.snapshots_where = sn.where("t");
  if (!c.snapshot_steps.empty() || !c.snapshot_t.empty()) {
    const bool after_zero =
        std::any_of(c.snapshot_steps.begin(), c.snapshot_steps.end(), [](long long s) { return s > 0; }) ||
        std::any_of(c.snapshot_t.begin(), c.snapshot_t.end(), [](double t) { return t > 0; });
    if (!after_zero)
      throw UsageError(sn.where(c.snapshot_steps.empty() ? "t" : "steps") +
                       ": the last snapshot must be after step 0 (the run ends at the last snapshot)");
  }
  if (c.snapshot_steps.empty() && c.snapshot_t.empty()) c.snapshot_steps = {500, 9000, 22000};  // the paper
}

void read_analysis_section(StrictTable& top, StudyConfig& c) {
  StrictTable an = top.sub("analysis");
  std::vector<std::string> tex;
  an.get("textures", tex);
  if (!tex.empty()) {
    c.textures.clear();
    for (const auto& t : tex) c.textures.push_back(analysis::parse_texture(t, an.where("textures")));
  }
  an.get("smooth_time", c.compare.smooth_time,
         [](double t) { return std::isfinite(t) ? "" : "must be a finite number (< 0: the default)"; });
  an.get("smooth_steps", c.compare.smooth_steps, [](long long n) {
    return n < 0 ? "must be >= 0" : n > kMaxSmoothSteps ? fmt::format("must be <= {}", kMaxSmoothSteps) : "";
  });
  an.get("eigenpairs", c.compare.eigen.num_pairs, [](long long n) {
    return n < 8                ? "must be >= 8"
           : n > kMaxEigenpairs ? fmt::format("must be <= {} (as `cortexfold compare --eigenpairs`)", kMaxEigenpairs)
                                : "";
  });
  if (an.has("eigenpairs")) c.eigenpairs_where = an.where("eigenpairs");
  std::string mass = analysis::to_string(analysis::kDefaultMass);
  std::vector<std::string> masses;
  for (const auto& m : analysis::kMassKinds) masses.emplace_back(m.name);
  an.get("mass", mass, masses);
  c.compare.mass = analysis::parse_mass(mass, an.where("mass"));
  an.get("render", c.render);
  an.get("wavelength", c.wavelength);
  an.finish();
}

void read_parallel_section(StrictTable& top, StudyConfig& c) {
  StrictTable par = top.sub("parallel");
  par.get("checkpoint_every", c.checkpoint_every, [](long long n) { return n >= 0 ? "" : "must be >= 0"; });
  par.get("checkpoint_seconds", c.checkpoint_seconds, [](double s) { return s >= 0 ? "" : "must be >= 0"; });
  par.get("jobs", c.jobs, [](long long n) { return n >= 0 ? "" : "must be >= 0 (0: one per thread)"; });
  par.finish();
}

void read_slurm_section(StrictTable& top, StudyConfig& c) {
  StrictTable sl = top.sub("slurm");
  SlurmConfig& s = c.slurm;
  sl.get("partition", s.partition);
  sl.get("account", s.account);
  sl.get("qos", s.qos);
  sl.get("time", s.time);
  if (sl.has("time")) check_slurm_time(s.time, sl.where("time"));
  sl.get("mem", s.mem);
  if (sl.has("mem")) check_slurm_memory(s.mem, sl.where("mem"));
  sl.get("cpus_per_task", s.cpus_per_task, [](long long n) { return n >= 1 && n <= 4096 ? "" : "must be 1 to 4096"; });
  sl.get("extra", s.extra);
  for (const std::string& e : s.extra) check_slurm_extra(e, sl.where("extra"));
  sl.get("tet_steps_per_cpu_second", s.tet_steps_per_cpu_second,
         [](double r) { return r > 0 && std::isfinite(r) ? "" : "must be > 0 (tet-steps per CPU-second)"; });
  sl.finish();
}

}  // namespace

StudyConfig parse_study_config(const std::string& text, const std::string& source, const fs::path& base_dir) {
  StudyConfig c;
  c.source = source;
  c.toml_text = text;
  toml::table root = parse_toml_string(text, source);
  StrictTable top(root, source);
  read_study_section(top, c);
  read_mesh_section(top, c, base_dir);
  // [grid] a/b here; [[grid.axis]] after the model sections (its keys are checked against them).
  const bool axes = grid_has_axes(root);
  if (!axes) read_grid_section(top, root, c);
  read_snapshots_section(top, c);
  read_analysis_section(top, c);
  read_parallel_section(top, c);
  read_slurm_section(top, c);
  // The model's sections go to the simulation's own strict parser; top.finish() is not called
  // because those keys are read there (every study section above was finished).
  apply_toml_table(root, source, c.sim, kStudySections);
  if (axes) read_grid_section(top, root, c);
  return c;
}

StudyConfig load_study_config(const std::string& path) {
  if (path.empty()) return parse_study_config(default_study_toml(), "<embedded default study>", fs::current_path());
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw IoError(path + ": is a folder, expected a study TOML file");
  check_input_file(path, "study configuration");
  std::ifstream is(path, std::ios::binary);
  if (!is) throw IoError(path + ": cannot read the study configuration");
  std::stringstream ss;
  ss << is.rdbuf();
  return parse_study_config(ss.str(), path, fs::absolute(path).parent_path());
}

}  // namespace cf
