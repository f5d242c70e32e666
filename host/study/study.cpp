#include "host/study/study.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <omp.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cortexfold/version.hpp"
#include "host/analysis/affine_fit.hpp"
#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"
#include "host/core/input_file.hpp"
#include "host/core/progress.hpp"
#include "host/core/signals.hpp"
#include "host/core/toml_reader.hpp"
#include "host/io/mesh_io.hpp"
#include "host/mesh/reorder.hpp"
#include "host/output/h5file.hpp"
#include "host/output/schema.hpp"
#include "host/sim/run.hpp"
#include "host/sim/simulation.hpp"
#include "host/study/local_jobs.hpp"
#include "host/study/slurm.hpp"

namespace cf {
namespace fs = std::filesystem;
using analysis::TextureKind;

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

const std::vector<std::string> kStudySections = {"study", "mesh", "grid", "snapshots", "analysis", "parallel"};

AxisRange read_axis(StrictTable& g, const std::string& key) {
  std::vector<double> v;
  g.get(key, v, [](double x) { return x > 0 && std::isfinite(x) ? "" : "must be > 0"; });
  std::vector<double> vals;
  g.get(key + "_values", vals, [](double x) { return x > 0 && std::isfinite(x) ? "" : "must be > 0"; });
  if (!v.empty() && !vals.empty())
    throw UsageError(g.where(key) + ": give " + key + " or " + key + "_values, not both");
  if (!vals.empty()) return AxisRange{vals};
  if (v.empty()) return AxisRange::from_range(0.9, 1.1, 0.02);  // the paper's grid
  if (v.size() != 3) throw UsageError(g.where(key) + ": expected [start, stop, step]");
  try {
    return AxisRange::from_range(v[0], v[1], v[2]);
  } catch (const UsageError& e) {
    throw UsageError(g.where(key) + ": " + e.what());
  }
}

TextureKind parse_texture(const std::string& s, const std::string& where_) {
  if (s == "A1") return TextureKind::A1;
  if (s == "A2") return TextureKind::A2;
  if (s == "A1curv") return TextureKind::A1Curvature;
  throw UsageError(where_ + ": texture '" + s + "' is not one of A1, A2, A1curv");
}

std::string texture_name(TextureKind t) { return analysis::to_string(t); }

int status_code(const std::string& s) {
  if (s == "OK") return 0;
  if (s.rfind("NODAL", 0) == 0) return 1;
  if (s.rfind("EIGEN", 0) == 0) return 2;
  if (s.rfind("GATE", 0) == 0) return 3;
  if (s.rfind("CONSTANT", 0) == 0) return 4;
  return 5;
}
constexpr const char* kStatusCodes = "0=OK 1=NODAL 2=EIGEN 3=GATE 4=CONSTANT 5=OTHER";

struct Prepared {
  TetMesh mesh;  ///< normalised, reordered reference mesh
  Normalization norm;
  SimConfig sim;  ///< resolved (a estimated from the reference mesh when not given)
  double dt = 0;
  long long steps = 0;
  std::vector<long long> snapshot_steps;  ///< resolved, includes 0 and steps
  RunMemoryEstimate run_memory;           ///< one member run (checked here, caps --jobs)
};

// create_directories, with the failure (a path under a file, a read-only or full disk) as an
// IoError naming the folder instead of an uncaught std::filesystem::filesystem_error.
void make_output_dirs(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw IoError(dir.string() + ": cannot create the output folder (" + ec.message() + "); choose another --out");
}

// Temporary files ("<name>.tmp-<pid>", host/core/atomic_file.hpp) left by a process that was
// killed: never read as results; removed when their writer is gone so reruns do not pile them up.
void remove_stale_temporaries(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    const auto at = n.rfind(".tmp-");
    if (at == std::string::npos) continue;
    const std::string pid = n.substr(at + 5);
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    const long p = std::stol(pid);
    if (::kill(static_cast<pid_t>(p), 0) != 0 && errno == ESRCH) fs::remove(e.path(), ec);
  }
}

Prepared prepare(const StudyConfig& cfg, bool quiet) {
  Prepared p;
  make_output_dirs(cfg.out_dir / "members");
  remove_stale_temporaries(cfg.out_dir);
  remove_stale_temporaries(cfg.out_dir / "members");
  std::string mesh_path = cfg.mesh_path;
  if (mesh_path.empty()) {
    // Generated once; later runs (resume, --member tasks, --merge) reuse the same file, so every
    // member simulates the same mesh whatever gmsh would do on another machine.
    mesh_path = (cfg.out_dir / "reference.mesh").string();
    if (!fs::exists(mesh_path)) {
      if (!quiet) spdlog::info("study: generating the reference mesh {}", mesh_path);
      TetMesh g = generate_ellipsoid(*cfg.generate);
      write_tet_mesh(g, mesh_path);
    }
  }
  p.mesh = load_tet_mesh(mesh_path);
  p.norm = normalize_mesh(p.mesh);
  reorder_for_locality(p.mesh);
  // Refused before the probe allocates a solver (host/sim/run.hpp; the limit comes from
  // --memory-limit via CORTEXFOLD_MEMORY_LIMIT, else the available memory).
  TetSurface surf = extract_surface(p.mesh);
  p.run_memory =
      estimate_run_memory(p.mesh.num_nodes(), p.mesh.num_tets(), surf.surface.num_vertices(), surf.surface.num_faces(),
                          cfg.snapshot_steps.size() + cfg.snapshot_t.size() + 2, false);
  check_run_memory(p.run_memory, resolve_memory_limit(""), mesh_path);
  Simulation probe(p.mesh, std::move(surf), cfg.sim);
  p.sim = probe.config();
  p.dt = probe.dt();
  std::vector<long long> req = cfg.snapshot_steps;
  for (double t : cfg.snapshot_t) req.push_back(std::llround(t / p.dt));
  if (req.empty()) throw UsageError(cfg.source + ": [snapshots] needs steps or t");
  p.steps = *std::max_element(req.begin(), req.end());
  if (p.steps <= 0) throw UsageError(cfg.source + ": [snapshots]: the last snapshot must be after step 0");
  p.snapshot_steps = resolve_snapshot_steps(req, p.steps);
  return p;
}

fs::path member_result(const StudyConfig& c, const Member& m) { return c.out_dir / "members" / (m.name() + ".h5"); }
fs::path member_analysis(const StudyConfig& c, const Member& m) {
  return c.out_dir / "members" / (m.name() + ".analysis.h5");
}

bool is_complete(const fs::path& p) {
  if (!fs::exists(p)) return false;
  try {
    h5::File::open_read(p);
    return true;
  } catch (const Error&) {
    return false;
  }
}

// An exclusive lock on <member>.h5.lock for as long as this process runs the member: a rerun
// started while a killed study's member processes are still writing their final checkpoints
// (or two Slurm tasks given the same index) waits instead of running the member twice. flock
// locks are released by the kernel when the holder dies, so a crash never leaves one behind.
class MemberLock {
 public:
  MemberLock(const fs::path& path, const std::string& label, bool quiet) {
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw IoError(path.string() + ": cannot create the member lock file (" + std::strerror(errno) + ")");
    if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
    if (!quiet) spdlog::info("{}: another process is running this member; waiting for it", label);
    while (::flock(fd_, LOCK_EX) != 0) {
      if (errno != EINTR) throw IoError(path.string() + ": cannot lock (" + std::strerror(errno) + ")");
      if (stop_requested()) throw Interrupted(label + ": stopped while waiting for the member lock", stop_requested());
    }
  }
  ~MemberLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  MemberLock(const MemberLock&) = delete;
  MemberLock& operator=(const MemberLock&) = delete;

 private:
  int fd_ = -1;
};

void run_member(const StudyConfig& cfg, const Prepared& p, const Member& m, const StudyOptions& opt) {
  const fs::path out = member_result(cfg, m);
  const MemberLock lock(fs::path(out.string() + ".lock"), fmt::format("member {} {}", m.index, m.name()), opt.quiet);
  if (is_complete(out)) {
    if (!opt.quiet) spdlog::info("study: member {} ({}) is complete, skipped", m.index, m.name());
    return;
  }
  RunSpec spec;
  spec.mesh = p.mesh;
  spec.norm = p.norm;
  spec.cfg = p.sim;
  spec.config_toml = cfg.toml_text;
  spec.perturb_a = m.a;
  spec.perturb_b = m.b;
  spec.steps = p.steps;
  spec.snapshot_steps = p.snapshot_steps;
  spec.out = out;
  spec.checkpoint_every = cfg.checkpoint_every;
  spec.checkpoint_seconds = cfg.checkpoint_seconds;
  spec.resume = true;
  spec.quiet = opt.quiet;
  spec.label = fmt::format("member {} {}", m.index, m.name());
  spec.command_line = fmt::format("cortexfold study {} --member {}", opt.config_path, m.index);
  run_simulation(spec);
}

// Everything the summary needs of one member, per snapshot step (index s).
struct MemberAnalysis {
  std::vector<double> frob, frob_A, norm_b, gi;
  // per texture
  std::vector<std::vector<double>> corr, corr_area, corr_rev, corr_rev_area;
  std::vector<std::vector<int>> status;
  std::vector<std::vector<int>> selection;  ///< 3 per step
  std::vector<std::vector<double>> flipped_fraction, degree;
  nlohmann::json detail = nlohmann::json::array();
};

MatX3r map_back(const MatX3r& Y, const Member& m) {
  const Eigen::Matrix3d Mi = m.M().inverse();
  MatX3r out(Y.rows(), 3);
  for (Eigen::Index i = 0; i < Y.rows(); ++i) out.row(i) = (Mi * Y.row(i).transpose()).transpose();
  return out;
}

void write_vec(h5::File& f, const std::string& path, const std::vector<double>& v) {
  f.write(path, v, {static_cast<hsize_t>(v.size())});
}

void analyse_member(const StudyConfig& cfg, const Prepared& p, const Member& m, const Member& ref,
                    bool last_member_render, bool ref_render) {
  const fs::path out = member_analysis(cfg, m);
  if (is_complete(out)) return;
  auto R = h5::File::open_read(member_result(cfg, ref));
  auto F = h5::File::open_read(member_result(cfg, m));
  const MatX3i tri = h5::read_surface_group(R).triangles_local;
  const auto& steps = p.snapshot_steps;
  const size_t nt = cfg.textures.size();
  MemberAnalysis a;
  a.corr.assign(nt, {});
  a.corr_area.assign(nt, {});
  a.corr_rev.assign(nt, {});
  a.corr_rev_area.assign(nt, {});
  a.status.assign(nt, {});
  a.selection.assign(nt, {});
  a.flipped_fraction.assign(nt, {});
  a.degree.assign(nt, {});
  const auto R0 = h5::read_snapshot(R, 0, false), F0 = h5::read_snapshot(F, 0, false);
  const analysis::AffineFit fit0 = analysis::fit_affine(R0.surface_positions, F0.surface_positions);
  auto A = h5::File::create(out);
  for (size_t s = 0; s < steps.size(); ++s) {
    const auto rs = h5::read_snapshot(R, steps[s], false), ms = h5::read_snapshot(F, steps[s], false);
    const analysis::AffineDrift d =
        analysis::affine_drift(analysis::fit_affine(rs.surface_positions, ms.surface_positions), fit0);
    a.frob.push_back(d.frob_M);
    a.frob_A.push_back(d.frob_A);
    a.norm_b.push_back(d.norm_b);
    a.gi.push_back(ms.gi);
    SurfaceMesh SA{rs.surface_positions, tri, "reference step " + std::to_string(steps[s])};
    SurfaceMesh SB{map_back(ms.surface_positions, m), tri, m.name() + " step " + std::to_string(steps[s])};
    for (size_t k = 0; k < nt; ++k) {
      analysis::CompareOptions o = cfg.compare;
      o.texture = cfg.textures[k];
      analysis::CompareResult r;
      std::string status;
      try {
        r = analysis::compare_surfaces(SA, SB, o);
        status = r.status;
      } catch (const DataError& e) {
        // A surface the analysis refuses (e.g. self-touching after folding) is a status of this
        // member and step, not the end of the study.
        status = std::string("OTHER: ") + e.what();
        r.r_ab.r = r.r_ba.r = r.r_ab_weighted.r = r.r_ba_weighted.r = NAN;
      }
      // The paper's direction: the member's texture resampled onto the reference's sphere.
      a.corr[k].push_back(r.r_ba.r);
      a.corr_area[k].push_back(r.r_ba_weighted.r);
      a.corr_rev[k].push_back(r.r_ab.r);
      a.corr_rev_area[k].push_back(r.r_ab_weighted.r);
      a.status[k].push_back(status_code(status));
      for (int c = 0; c < 3; ++c) a.selection[k].push_back(r.b.selection.index[static_cast<size_t>(c)]);
      a.flipped_fraction[k].push_back(r.b.quality.flipped_area_fraction);
      a.degree[k].push_back(r.b.quality.degree);
      a.detail.push_back({{"step", steps[s]},
                          {"texture", texture_name(cfg.textures[k])},
                          {"status", status},
                          {"selection_member", r.b.selection.index},
                          {"selection_reference", r.a.selection.index},
                          {"flipped_member", r.b.quality.flipped},
                          {"degree_member", r.b.quality.degree},
                          {"smooth_time", r.smooth_time}});
      const bool last = s + 1 == steps.size();
      if (last && last_member_render && k + 1 == nt) {
        std::vector<double> pos(SB.V.data(), SB.V.data() + SB.V.size());
        A.write("/render/positions", pos, {static_cast<hsize_t>(SB.V.rows()), 3});
        std::vector<double> tex(r.b.texture.data(), r.b.texture.data() + r.b.texture.size());
        write_vec(A, "/render/texture", tex);
        A.set_attr("/render", "texture", texture_name(cfg.textures[k]));
      }
      if (ref_render && k + 1 == nt && (s == 1 || last) && r.a.eig.vectors.cols() >= 7) {
        const std::string g = s == 1 ? "/render/eigen/smooth" : "/render/eigen/folded";
        const Eigen::Index nv = r.a.eig.vectors.rows();
        std::vector<double> U(static_cast<size_t>(6 * nv));
        for (int j = 0; j < 6; ++j)
          for (Eigen::Index i = 0; i < nv; ++i) U[static_cast<size_t>(j * nv + i)] = r.a.eig.vectors(i, j + 1);
        A.write(g + "/eigenvectors", U, {6, static_cast<hsize_t>(nv)});
        std::vector<double> pos(SA.V.data(), SA.V.data() + SA.V.size());
        A.write(g + "/positions", pos, {static_cast<hsize_t>(nv), 3});
        std::vector<std::int32_t> sel(r.a.selection.index.begin(), r.a.selection.index.end());
        A.write(g + "/selected", sel, {3});
        A.set_attr(g, "step", static_cast<std::int64_t>(steps[s]));
      }
    }
  }
  std::vector<std::int64_t> st(steps.begin(), steps.end());
  A.write("/steps", st, {static_cast<hsize_t>(st.size())});
  write_vec(A, "/frob", a.frob);
  write_vec(A, "/frob_A", a.frob_A);
  write_vec(A, "/norm_b", a.norm_b);
  write_vec(A, "/gi", a.gi);
  for (size_t k = 0; k < nt; ++k) {
    const std::string t = "/" + texture_name(cfg.textures[k]);
    write_vec(A, t + "/corr", a.corr[k]);
    write_vec(A, t + "/corr_area", a.corr_area[k]);
    write_vec(A, t + "/corr_rev", a.corr_rev[k]);
    write_vec(A, t + "/corr_rev_area", a.corr_rev_area[k]);
    A.write(t + "/status", a.status[k], {static_cast<hsize_t>(steps.size())});
    A.write(t + "/selection", a.selection[k], {static_cast<hsize_t>(steps.size()), 3});
    write_vec(A, t + "/flipped_area_fraction", a.flipped_fraction[k]);
    write_vec(A, t + "/degree", a.degree[k]);
  }
  A.write_string("/detail_json", a.detail.dump());
  A.set_attr("/", "a", m.a);
  A.set_attr("/", "b", m.b);
  A.commit();
}

fs::path write_summary(const StudyConfig& cfg, const Prepared& p, const std::vector<Member>& members,
                       const Member& ref) {
  const size_t na = cfg.grid.a.values.size(), nb = cfg.grid.b.values.size(), ns = p.snapshot_steps.size();
  const fs::path path = cfg.out_dir / "summary.h5";
  auto S = h5::File::create(path);
  h5::write_provenance(S, "cortexfold study " + cfg.source, omp_get_max_threads());
  h5::write_config(S, cfg.toml_text, sim_config_to_json(p.sim));
  S.set_attr("/", "study", cfg.name);
  S.write("/grid/a", cfg.grid.a.values, {na});
  S.write("/grid/b", cfg.grid.b.values, {nb});
  std::vector<std::int64_t> st(p.snapshot_steps.begin(), p.snapshot_steps.end());
  S.write("/steps", st, {ns});
  std::vector<double> t;
  for (long long s : st) t.push_back(static_cast<double>(s) * p.dt);
  S.write("/t", t, {ns});
  S.set_attr("/", "dt", p.dt);
  S.set_attr("/", "reference_member", static_cast<std::int64_t>(ref.index));
  const std::vector<hsize_t> dims{ns, na, nb};
  auto grid_of = [&](auto read) {
    std::vector<double> g(ns * na * nb, NAN);
    for (const Member& m : members) {
      auto f = h5::File::open_read(member_analysis(cfg, m));
      std::vector<double> v = read(f);
      for (size_t s = 0; s < ns; ++s) g[(s * na + static_cast<size_t>(m.ia)) * nb + static_cast<size_t>(m.ib)] = v[s];
    }
    return g;
  };
  S.write("/frob", grid_of([](const h5::File& f) { return f.read_double("/frob"); }), dims);
  S.write("/frob_A", grid_of([](const h5::File& f) { return f.read_double("/frob_A"); }), dims);
  S.write("/norm_b", grid_of([](const h5::File& f) { return f.read_double("/norm_b"); }), dims);
  S.write("/gi", grid_of([](const h5::File& f) { return f.read_double("/gi"); }), dims);
  for (TextureKind tk : cfg.textures) {
    const std::string tn = texture_name(tk);
    for (auto [src, dst] : std::vector<std::pair<std::string, std::string>>{
             {"corr", "/corr/" + tn + "/plain"},
             {"corr_area", "/corr/" + tn + "/area"},
             {"corr_rev", "/corr_reverse/" + tn + "/plain"},
             {"corr_rev_area", "/corr_reverse/" + tn + "/area"},
             {"flipped_area_fraction", "/map/" + tn + "/flipped_area_fraction"},
             {"degree", "/map/" + tn + "/degree"}}) {
      const std::string s = "/" + tn + "/" + src;
      S.write(dst, grid_of([&](const h5::File& f) { return f.read_double(s); }), dims);
    }
    std::vector<std::int32_t> status(ns * na * nb, 5), sel(ns * na * nb * 3, 0);
    for (const Member& m : members) {
      auto f = h5::File::open_read(member_analysis(cfg, m));
      auto v = f.read_int32("/" + tn + "/status");
      auto q = f.read_int32("/" + tn + "/selection");
      for (size_t s = 0; s < ns; ++s) {
        const size_t cell = (s * na + static_cast<size_t>(m.ia)) * nb + static_cast<size_t>(m.ib);
        status[cell] = v[s];
        for (int c = 0; c < 3; ++c) sel[cell * 3 + static_cast<size_t>(c)] = q[s * 3 + static_cast<size_t>(c)];
      }
    }
    S.write("/status/" + tn, status, dims);
    S.set_attr("/status/" + tn, "codes", kStatusCodes);
    S.write("/selection/" + tn, sel, {ns, na, nb, 3});
  }
  nlohmann::json detail = nlohmann::json::object();
  for (const Member& m : members) {
    auto f = h5::File::open_read(member_analysis(cfg, m));
    detail[m.name()] = nlohmann::json::parse(f.read_string("/detail_json"));
  }
  S.write_string("/members_json", detail.dump());
  // Figure data: folded surfaces of the corner and centre members, eigenfunctions of the reference.
  auto R = h5::File::open_read(member_result(cfg, ref));
  const MatX3i tri = h5::read_surface_group(R).triangles_local;
  std::vector<std::int32_t> tv(tri.data(), tri.data() + tri.size());
  S.create_group("/render/members");
  S.set_attr("/render/members", "step", static_cast<std::int64_t>(p.snapshot_steps.back()));
  for (const Member& m : members) {
    auto f = h5::File::open_read(member_analysis(cfg, m));
    if (!f.exists("/render/positions")) continue;
    const std::string g = "/render/members/" + m.name();
    std::vector<hsize_t> d;
    S.write(g + "/positions", f.read_double("/render/positions", &d), d);
    S.write(g + "/texture", f.read_double("/render/texture", &d), d);
    S.write(g + "/triangles", tv, {static_cast<hsize_t>(tri.rows()), 3});
    S.set_attr(g, "a", m.a);
    S.set_attr(g, "b", m.b);
    S.set_attr("/render/members", "texture", f.attr_string("/render", "texture"));
  }
  {
    auto f = h5::File::open_read(member_analysis(cfg, ref));
    for (const char* k : {"smooth", "folded"}) {
      const std::string g = std::string("/render/eigen/") + k;
      if (!f.exists(g)) continue;
      std::vector<hsize_t> d;
      S.write(g + "/eigenvectors", f.read_double(g + "/eigenvectors", &d), d);
      S.write(g + "/positions", f.read_double(g + "/positions", &d), d);
      S.write(g + "/triangles", tv, {static_cast<hsize_t>(tri.rows()), 3});
      auto sel = f.read_int32(g + "/selected");
      S.write(g + "/selected", sel, {3});
      S.set_attr(g, "step", f.attr_int(g, "step"));
    }
  }
  S.commit();
  return path;
}

bool render_member(const StudyConfig& cfg, const Member& m) {
  if (!cfg.render) return false;
  auto pick = [](const std::vector<double>& v, double x) {
    return x == v.front() || x == v.back() || std::abs(x - 1.0) < 1e-12;
  };
  return pick(cfg.grid.a.values, m.a) && pick(cfg.grid.b.values, m.b);
}

}  // namespace

StudyConfig parse_study_config(const std::string& text, const std::string& source, const fs::path& base_dir) {
  StudyConfig c;
  c.source = source;
  c.toml_text = text;
  toml::table root = parse_toml_string(text, source);
  StrictTable top(root, source);
  StrictTable st = top.sub("study");
  st.get("name", c.name);
  std::string out = c.out_dir.string();
  st.get("out", out);
  c.out_dir = out;
  st.finish();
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
  if (c.mesh_path.empty() && !c.generate) throw UsageError(source + ": [mesh] needs path = \"...\" or [mesh.generate]");
  StrictTable grid = top.sub("grid");
  c.grid.a = read_axis(grid, "a");
  c.grid.b = read_axis(grid, "b");
  grid.finish();
  try {
    c.grid.reference_index();  // the grid must hold (1, 1)
  } catch (const UsageError& e) {
    auto has_one = [](const AxisRange& r) {
      return std::any_of(r.values.begin(), r.values.end(), [](double v) { return std::abs(v - 1) < 1e-12; });
    };
    const std::string axis = has_one(c.grid.a) ? "b" : "a";
    throw UsageError(grid.where(grid.has(axis + "_values") ? axis + "_values" : axis) + ": " + e.what());
  }
  StrictTable sn = top.sub("snapshots");
  sn.get("steps", c.snapshot_steps, [](long long s) { return s >= 0 ? "" : "must be >= 0"; });
  sn.get("t", c.snapshot_t, [](double t) { return t >= 0 && std::isfinite(t) ? "" : "must be >= 0"; });
  sn.finish();
  if (!c.snapshot_steps.empty() || !c.snapshot_t.empty()) {
    const bool after_zero =
        std::any_of(c.snapshot_steps.begin(), c.snapshot_steps.end(), [](long long s) { return s > 0; }) ||
        std::any_of(c.snapshot_t.begin(), c.snapshot_t.end(), [](double t) { return t > 0; });
    if (!after_zero)
      throw UsageError(sn.where(c.snapshot_steps.empty() ? "t" : "steps") +
                       ": the last snapshot must be after step 0 (the run ends at the last snapshot)");
  }
  if (c.snapshot_steps.empty() && c.snapshot_t.empty()) c.snapshot_steps = {500, 9000, 22000};  // the paper
  StrictTable an = top.sub("analysis");
  std::vector<std::string> tex;
  an.get("textures", tex);
  if (!tex.empty()) {
    c.textures.clear();
    for (const auto& t : tex) c.textures.push_back(parse_texture(t, an.where("textures")));
  }
  an.get("smooth_time", c.compare.smooth_time,
         [](double t) { return std::isfinite(t) ? "" : "must be a finite number (< 0: the default)"; });
  an.get("smooth_steps", c.compare.smooth_steps, [](long long n) { return n >= 0 ? "" : "must be >= 0"; });
  an.get("eigenpairs", c.compare.eigen.num_pairs, [](long long n) { return n >= 8 ? "" : "must be >= 8"; });
  std::string mass = "consistent";
  an.get("mass", mass, {"consistent", "lumped"});
  c.compare.mass = mass == "lumped" ? analysis::MassKind::Lumped : analysis::MassKind::Consistent;
  an.get("render", c.render);
  an.finish();
  StrictTable par = top.sub("parallel");
  par.get("checkpoint_every", c.checkpoint_every, [](long long n) { return n >= 0 ? "" : "must be >= 0"; });
  par.get("checkpoint_seconds", c.checkpoint_seconds, [](double s) { return s >= 0 ? "" : "must be >= 0"; });
  par.get("jobs", c.jobs, [](long long n) { return n >= 0 ? "" : "must be >= 0 (0: one per thread)"; });
  par.finish();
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

// How many members run at once (StudyConfig::jobs): 1 under MPI, for --member, without the
// executable's path, or with one thread; otherwise the request, or auto = one per thread capped
// by the memory limit (each child is one member run: host/sim/run.hpp's estimate).
void resolve_jobs(const StudyConfig& cfg, const StudyOptions& opt, const Prepared& p, int pending,
                  MemberProcessSpec& spec) {
  spec.jobs = 1;
  const int threads = omp_get_max_threads();
  const long long requested = opt.jobs >= 0 ? opt.jobs : cfg.jobs;
  // Under MPI (a barrier is set) ranks are the parallelism; forking an MPI process is unsafe.
  if (opt.mpi_size > 1 || opt.barrier || opt.member >= 0 || opt.binary.empty() || pending < 2 || requested == 1) return;
  long long j = requested > 0 ? requested : threads;
  if (requested == 0) {
    const size64_t per_member = p.run_memory.total();
    const MemoryLimit limit = resolve_memory_limit("");
    if (limit.enforce && per_member > 0) j = std::min<long long>(j, std::max<long long>(1, limit.bytes / per_member));
  }
  j = std::min<long long>(j, pending);
  if (j < 2) return;
  spec.jobs = static_cast<int>(j);
  spec.threads_per_job = std::max(1, threads / spec.jobs);
  spec.binary = opt.binary;
  spec.quiet = opt.quiet;
  spec.base_args = {"study"};
  if (!opt.config_path.empty()) spec.base_args.push_back(opt.config_path);
  spec.base_args.insert(spec.base_args.end(), {"--out", fs::absolute(cfg.out_dir).string(), "--quiet", "--no-figures"});
}

fs::path run_study(const StudyConfig& cfg, const StudyOptions& opt) {
  const std::vector<Member> members = cfg.grid.members();
  const Member ref = members[static_cast<size_t>(cfg.grid.reference_index())];
  // Before anything is created: a config naming a missing mesh is a usage error (every mode
  // needs the mesh). Not in parse_study_config, so configs can be read where the mesh is not.
  if (!cfg.mesh_path.empty() && !fs::is_regular_file(cfg.mesh_path))
    throw UsageError((cfg.mesh_path_where.empty() ? cfg.source + ": mesh.path" : cfg.mesh_path_where) +
                     ": no mesh file at " + cfg.mesh_path +
                     " (relative paths are relative to the config file's folder)");
  make_output_dirs(cfg.out_dir);
  check_writable(cfg.out_dir / "summary.h5");
  if (opt.slurm) {
    // The reference mesh is generated here, once, so the array tasks do not all generate it.
    prepare(cfg, opt.quiet);
    SlurmOptions so;
    so.binary = opt.binary;
    so.config = opt.config_path.empty() ? fs::path() : fs::absolute(opt.config_path);
    so.out_dir = fs::absolute(cfg.out_dir);
    so.members = static_cast<int>(members.size());
    so.job_name = "cortexfold-" + cfg.name;
    auto s = write_slurm_scripts(so);
    fmt::print("wrote {}, {} and {}; submit with: bash {}\n", s.array_script.string(), s.merge_script.string(),
               s.submit_script.string(), s.submit_script.string());
    return {};
  }
  Prepared p = prepare(cfg, opt.quiet);
  if (opt.member >= 0) {
    if (opt.member >= static_cast<int>(members.size()))
      throw UsageError(fmt::format("--member {}: the study has members 0..{}", opt.member, members.size() - 1));
    run_member(cfg, p, members[static_cast<size_t>(opt.member)], opt);
    return {};
  }
  if (!opt.merge) {
    Progress prog("study", static_cast<long long>(members.size()), "members", opt.quiet, 0.0);
    long long done = 0;
    MemberProcessSpec jobs;
    std::vector<const Member*> pending;
    for (const Member& m : members)
      if (!is_complete(member_result(cfg, m))) pending.push_back(&m);
    resolve_jobs(cfg, opt, p, static_cast<int>(pending.size()), jobs);
    if (jobs.jobs > 1) {
      done = static_cast<long long>(members.size() - pending.size());
      prog.update(done, "");
      if (!opt.quiet)
        spdlog::info("study: {} members to run, {} at a time as processes of {} thread(s) each", pending.size(),
                     jobs.jobs, jobs.threads_per_job);
      for (const Member* m : pending) {
        jobs.members.push_back(m->index);
        jobs.names.push_back(m->name());
      }
      run_member_processes(jobs, [&](int k) { prog.update(++done, members[static_cast<size_t>(k)].name()); });
    } else {
      for (const Member& m : members) {
        if (m.index % opt.mpi_size == opt.mpi_rank) run_member(cfg, p, m, opt);
        prog.update(++done, m.name());
      }
    }
    prog.finish();
    if (opt.barrier) opt.barrier();
    if (opt.mpi_rank != 0) return {};
  }
  for (const Member& m : members) {
    if (!is_complete(member_result(cfg, m)))
      throw DataError("incomplete-study", fmt::format("{}: member {} ({}) has no complete result; run its simulation "
                                                      "(cortexfold study CONFIG --member {}) before --merge",
                                                      member_result(cfg, m).string(), m.index, m.name(), m.index));
  }
  Progress prog("analysis", static_cast<long long>(members.size()), "members", opt.quiet, 0.0);
  long long done = 0;
  for (const Member& m : members) {
    analyse_member(cfg, p, m, ref, render_member(cfg, m), m.index == ref.index);
    prog.update(++done, m.name());
  }
  prog.finish();
  const fs::path summary = write_summary(cfg, p, members, ref);
  if (!opt.quiet) spdlog::info("study: wrote {}", summary.string());
  if (opt.figures) {
    const fs::path script = fs::path(kSourceDir) / "scripts" / "plot_study.py";
    const std::string cmd = fmt::format("/usr/bin/python3 '{}' '{}' --outdir '{}'{}", script.string(), summary.string(),
                                        (cfg.out_dir / "figures").string(), opt.quiet ? " > /dev/null" : "");
    if (std::system(cmd.c_str()) != 0)
      throw IoError("the figures were not made (" + cmd + " failed); the summary " + summary.string() +
                    " is complete: rerun that command after installing python3-matplotlib and python3-h5py");
  }
  return summary;
}

}  // namespace cf
