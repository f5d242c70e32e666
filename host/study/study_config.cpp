#include "host/study/study_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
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

void read_grid_section(StrictTable& top, StudyConfig& c) {
  StrictTable grid = top.sub("grid");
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
  grid.finish();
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
  read_grid_section(top, c);
  read_snapshots_section(top, c);
  read_analysis_section(top, c);
  read_parallel_section(top, c);
  read_slurm_section(top, c);
  // The model's sections go to the simulation's own strict parser; top.finish() is not called
  // because those keys are read there (every study section above was finished).
  apply_toml_table(root, source, c.sim, kStudySections);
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
