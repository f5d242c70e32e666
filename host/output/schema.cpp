#include "host/output/schema.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <ctime>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "cortexfold/version.hpp"
#include "host/core/error.hpp"

namespace cf::h5 {
namespace fs = std::filesystem;

namespace {

std::vector<double> flat(const MatX3r& m) { return std::vector<double>(m.data(), m.data() + m.size()); }

template <class Mat>
std::vector<std::int32_t> flat_i(const Mat& m) {
  return std::vector<std::int32_t>(m.data(), m.data() + m.size());
}

[[noreturn]] void bad(const File& f, const std::string& what) {
  throw DataError("h5-schema",
                  f.path().string() + ": " + what + " (not a cortexfold result file, or written by another version)");
}

// Reads an n x `cols` dataset; checks the column count (and the row count when rows >= 0).
template <class T>
std::vector<T> read_table(const File& f, const std::string& p, std::size_t cols, long long rows,
                          std::size_t* rows_out) {
  std::vector<hsize_t> d;
  std::vector<T> v;
  if constexpr (std::is_same_v<T, double>) {
    v = f.read_double(p, &d);
  } else {
    v = f.read_int32(p, &d);
  }
  bool ok = cols == 0 ? d.size() == 1 : (d.size() == 2 && d[1] == cols);
  if (ok && rows >= 0) ok = d[0] == static_cast<hsize_t>(rows);
  if (!ok) {
    std::string got;
    for (std::size_t i = 0; i < d.size(); ++i) got += (i ? " x " : "") + std::to_string(d[i]);
    std::string want =
        (rows >= 0 ? std::to_string(rows) : std::string("n")) + (cols ? " x " + std::to_string(cols) : std::string());
    bad(f, "dataset " + p + " has shape [" + got + "], expected [" + want + "]");
  }
  if (rows_out) *rows_out = d.empty() ? 0 : static_cast<std::size_t>(d[0]);
  return v;
}

void check_index_range(const File& f, const std::string& p, const std::vector<std::int32_t>& v, std::int64_t n) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] < 0 || v[i] >= n) {
      bad(f, "dataset " + p + " entry " + std::to_string(i) + " = " + std::to_string(v[i]) + " is outside [0, " +
                 std::to_string(n) + ")");
    }
  }
}

std::string utc_now_iso8601() {
  std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string host_name() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

}  // namespace

// ------------------------------------------------------------------------------ provenance, config

void write_provenance(File& f, const std::string& command_line, int omp_threads) {
  f.set_attr("/", "version", std::string(kVersion));
  f.set_attr("/", "git_hash", std::string(kGitHash));
  f.set_attr("/", "host", host_name());
  f.set_attr("/", "created_utc", utc_now_iso8601());
  f.set_attr("/", "omp_threads", static_cast<std::int64_t>(omp_threads));
  f.set_attr("/", "command_line", command_line);
  unsigned maj = 0, min = 0, rel = 0;
  H5get_libversion(&maj, &min, &rel);
  f.set_attr("/", "hdf5_version", std::to_string(maj) + "." + std::to_string(min) + "." + std::to_string(rel));
}

Provenance read_provenance(const File& f) {
  Provenance p;
  p.version = f.attr_string("/", "version");
  p.git_hash = f.attr_string("/", "git_hash");
  p.host = f.attr_string("/", "host");
  p.created_utc = f.attr_string("/", "created_utc");
  p.omp_threads = f.attr_int("/", "omp_threads");
  p.command_line = f.attr_string("/", "command_line");
  p.hdf5_version = f.attr_string("/", "hdf5_version");
  return p;
}

void write_config(File& f, const std::string& toml_text, const std::string& json_text) {
  f.write_string("/config/toml", toml_text);
  f.write_string("/config/json", json_text);
}

ConfigText read_config(const File& f) { return {f.read_string("/config/toml"), f.read_string("/config/json")}; }

// ------------------------------------------------------------------------------ mesh

void write_mesh_group(File& f, const TetMesh& mesh, const Normalization& norm, const TetSurface* surface) {
  const auto N = static_cast<std::size_t>(mesh.nodes.rows());
  const auto T = static_cast<std::size_t>(mesh.tets.rows());
  auto fail = [&](const std::string& m) {
    throw std::invalid_argument("write_mesh_group(" + f.path().string() + "): " + m);
  };
  if (mesh.node_input_id.size() != N)
    fail("node_input_id has " + std::to_string(mesh.node_input_id.size()) + " entries for " + std::to_string(N) +
         " nodes");
  if (mesh.tet_input_id.size() != T)
    fail("tet_input_id has " + std::to_string(mesh.tet_input_id.size()) + " entries for " + std::to_string(T) +
         " tets");
  if (mesh.tet_domain.size() != T)
    fail("tet_domain has " + std::to_string(mesh.tet_domain.size()) + " entries for " + std::to_string(T) + " tets");
  for (Eigen::Index i = 0; i < mesh.tets.size(); ++i) {
    if (mesh.tets.data()[i] < 0 || static_cast<std::size_t>(mesh.tets.data()[i]) >= N) fail("tet index out of range");
  }
  f.create_group("/mesh");
  f.set_attr("/mesh", "source", mesh.source);
  f.write("/mesh/nodes", flat(mesh.nodes), {N, 3});
  f.write("/mesh/tets", flat_i(mesh.tets), {T, 4});
  f.write("/mesh/node_input_id", std::vector<std::int32_t>(mesh.node_input_id.begin(), mesh.node_input_id.end()), {N});
  f.write("/mesh/tet_input_id", std::vector<std::int32_t>(mesh.tet_input_id.begin(), mesh.tet_input_id.end()), {T});
  f.write("/mesh/tet_domain", std::vector<std::int32_t>(mesh.tet_domain.begin(), mesh.tet_domain.end()), {T});
  f.write("/mesh/normalization/center", std::vector<double>{norm.center.x(), norm.center.y(), norm.center.z()}, {3});
  f.set_attr("/mesh/normalization", "scale", norm.scale);
  if (!surface) return;

  const SurfaceMesh& s = surface->surface;
  const auto V = surface->surf_to_node.size();
  const auto F = static_cast<std::size_t>(s.F.rows());
  std::vector<std::int32_t> nodes(V), tri_local = flat_i(s.F), tri_vol(tri_local.size());
  for (std::size_t i = 0; i < V; ++i) {
    nodes[i] = surface->surf_to_node[i].v;
    if (nodes[i] < 0 || static_cast<std::size_t>(nodes[i]) >= N)
      fail("surf_to_node[" + std::to_string(i) + "] out of range");
  }
  for (std::size_t k = 0; k < tri_local.size(); ++k) {
    if (tri_local[k] < 0 || static_cast<std::size_t>(tri_local[k]) >= V) fail("surface triangle index out of range");
    tri_vol[k] = nodes[static_cast<std::size_t>(tri_local[k])];
  }
  f.write("/mesh/surface/nodes", nodes, {V});
  f.write("/mesh/surface/triangles", tri_vol, {F, 3});
  f.write("/mesh/surface/triangles_local", tri_local, {F, 3});
  if (!surface->face_tet.empty()) {
    if (surface->face_tet.size() != F)
      fail("face_tet has " + std::to_string(surface->face_tet.size()) + " entries for " + std::to_string(F) + " faces");
    std::vector<std::int32_t> ft(F);
    for (std::size_t i = 0; i < F; ++i) ft[i] = surface->face_tet[i].v;
    f.write("/mesh/surface/face_tet", ft, {F});
  }
}

StoredMesh read_mesh_group(const File& f) {
  StoredMesh out;
  TetMesh& m = out.mesh;
  std::size_t N = 0, T = 0;
  std::vector<double> nodes = read_table<double>(f, "/mesh/nodes", 3, -1, &N);
  std::vector<std::int32_t> tets = read_table<std::int32_t>(f, "/mesh/tets", 4, -1, &T);
  check_index_range(f, "/mesh/tets", tets, static_cast<std::int64_t>(N));
  m.nodes = Eigen::Map<const MatX3r>(nodes.data(), static_cast<Eigen::Index>(N), 3);
  m.tets = Eigen::Map<const MatX4i>(tets.data(), static_cast<Eigen::Index>(T), 4);
  auto nid = read_table<std::int32_t>(f, "/mesh/node_input_id", 0, static_cast<long long>(N), nullptr);
  auto tid = read_table<std::int32_t>(f, "/mesh/tet_input_id", 0, static_cast<long long>(T), nullptr);
  auto dom = read_table<std::int32_t>(f, "/mesh/tet_domain", 0, static_cast<long long>(T), nullptr);
  m.node_input_id.assign(nid.begin(), nid.end());
  m.tet_input_id.assign(tid.begin(), tid.end());
  m.tet_domain.assign(dom.begin(), dom.end());
  m.source = f.has_attr("/mesh", "source") ? f.attr_string("/mesh", "source") : f.path().string();
  auto c = read_table<double>(f, "/mesh/normalization/center", 0, 3, nullptr);
  out.norm.center = Eigen::Vector3d(c[0], c[1], c[2]);
  out.norm.scale = f.attr_double("/mesh/normalization", "scale");
  if (!(out.norm.scale > 0))
    bad(f, "/mesh/normalization scale = " + std::to_string(out.norm.scale) + " is not positive");
  return out;
}

bool has_surface_group(const File& f) { return f.exists("/mesh/surface/nodes"); }

StoredSurface read_surface_group(const File& f) {
  StoredSurface s;
  std::vector<hsize_t> nd = f.dims("/mesh/nodes");
  const auto N = static_cast<std::int64_t>(nd.empty() ? 0 : nd[0]);
  std::size_t V = 0, F = 0;
  auto nodes = read_table<std::int32_t>(f, "/mesh/surface/nodes", 0, -1, &V);
  check_index_range(f, "/mesh/surface/nodes", nodes, N);
  auto loc = read_table<std::int32_t>(f, "/mesh/surface/triangles_local", 3, -1, &F);
  check_index_range(f, "/mesh/surface/triangles_local", loc, static_cast<std::int64_t>(V));
  auto vol = read_table<std::int32_t>(f, "/mesh/surface/triangles", 3, static_cast<long long>(F), nullptr);
  check_index_range(f, "/mesh/surface/triangles", vol, N);
  for (std::size_t k = 0; k < loc.size(); ++k) {
    if (vol[k] != nodes[static_cast<std::size_t>(loc[k])]) {
      bad(f, "/mesh/surface/triangles and triangles_local disagree at triangle " + std::to_string(k / 3));
    }
  }
  s.surf_to_node.reserve(V);
  for (auto v : nodes) s.surf_to_node.emplace_back(v);
  s.triangles_local = Eigen::Map<const MatX3i>(loc.data(), static_cast<Eigen::Index>(F), 3);
  s.triangles = Eigen::Map<const MatX3i>(vol.data(), static_cast<Eigen::Index>(F), 3);
  if (f.exists("/mesh/surface/face_tet")) {
    auto ft = read_table<std::int32_t>(f, "/mesh/surface/face_tet", 0, static_cast<long long>(F), nullptr);
    for (auto t : ft) s.face_tet.emplace_back(t);
  }
  return s;
}

// ------------------------------------------------------------------------------ snapshots

std::string snapshot_group_name(std::int64_t step) {
  if (step < 0) throw std::invalid_argument("snapshot step " + std::to_string(step) + " is negative");
  char buf[40];
  std::snprintf(buf, sizeof buf, "/snapshots/%06" PRId64, step);
  return buf;
}

void write_snapshot(File& f, const SnapshotRecord& s) {
  const std::string g = snapshot_group_name(s.step);
  const auto V = static_cast<std::size_t>(s.surface_positions.rows());
  auto rows_of = [&](const std::string& p) -> long long {
    std::vector<hsize_t> d = f.dims(p);
    return d.empty() ? -1 : static_cast<long long>(d[0]);
  };
  if (f.exists("/mesh/surface/nodes") && rows_of("/mesh/surface/nodes") != static_cast<long long>(V)) {
    throw std::invalid_argument("write_snapshot(" + f.path().string() + ", step " + std::to_string(s.step) +
                                "): " + std::to_string(V) + " surface positions for " +
                                std::to_string(rows_of("/mesh/surface/nodes")) + " surface vertices");
  }
  const auto N = static_cast<std::size_t>(s.node_positions.rows());
  if (N > 0 && f.exists("/mesh/nodes") && rows_of("/mesh/nodes") != static_cast<long long>(N)) {
    throw std::invalid_argument("write_snapshot(" + f.path().string() + ", step " + std::to_string(s.step) +
                                "): " + std::to_string(N) + " node positions for " +
                                std::to_string(rows_of("/mesh/nodes")) + " mesh nodes");
  }
  f.create_group(g);
  f.write(g + "/surface_positions", flat(s.surface_positions), {V, 3});
  if (N > 0) f.write(g + "/node_positions", flat(s.node_positions), {N, 3});
  f.set_attr(g, "step", s.step);
  f.set_attr(g, "t", s.t);
  f.set_attr(g, "dt", s.dt);
  f.set_attr(g, "alpha", s.alpha);
  f.set_attr(g, "H", s.H);
  f.set_attr(g, "elastic_energy", s.elastic_energy);
  f.set_attr(g, "kinetic_energy", s.kinetic_energy);
  f.set_attr(g, "inverted", s.inverted);
  f.set_attr(g, "area", s.area);
  f.set_attr(g, "volume", s.volume);
  f.set_attr(g, "gi", s.gi);
}

std::vector<std::int64_t> list_snapshots(const File& f) {
  std::vector<std::int64_t> steps;
  if (!f.exists("/snapshots")) return steps;
  for (const std::string& name : f.list("/snapshots")) {
    bool digits =
        !name.empty() && std::all_of(name.begin(), name.end(), [](unsigned char ch) { return std::isdigit(ch); });
    if (!digits) continue;  // foreign groups are ignored; names are ours: zero-padded steps
    steps.push_back(std::stoll(name));
  }
  std::sort(steps.begin(), steps.end());
  return steps;
}

SnapshotRecord read_snapshot(const File& f, std::int64_t step, bool with_nodes) {
  const std::string g = snapshot_group_name(step);
  if (!f.exists(g)) {
    auto steps = list_snapshots(f);
    std::string have;
    for (std::size_t i = 0; i < steps.size() && i < 20; ++i) have += (i ? " " : "") + std::to_string(steps[i]);
    if (steps.size() > 20) have += " ...";
    throw DataError("h5-missing", f.path().string() + ": no snapshot at step " + std::to_string(step) +
                                      (steps.empty() ? std::string(" (the file has no snapshots)")
                                                     : " (steps stored: " + have + ")"));
  }
  SnapshotRecord s;
  s.step = f.attr_int(g, "step");
  if (s.step != step) bad(f, g + " has attribute step = " + std::to_string(s.step));
  s.t = f.attr_double(g, "t");
  s.dt = f.attr_double(g, "dt");
  s.alpha = f.attr_double(g, "alpha");
  s.H = f.attr_double(g, "H");
  s.elastic_energy = f.attr_double(g, "elastic_energy");
  s.kinetic_energy = f.attr_double(g, "kinetic_energy");
  s.inverted = f.attr_int(g, "inverted");
  s.area = f.attr_double(g, "area");
  s.volume = f.attr_double(g, "volume");
  s.gi = f.attr_double(g, "gi");
  // One row per surface vertex (/mesh/surface/nodes) and per node (/mesh/nodes): a truncated or
  // foreign positions dataset is named here, with both shapes, before any triangle uses it.
  auto rows_must_match = [&](const std::string& p, const std::string& per) {
    if (!f.exists(per)) return;
    const std::vector<hsize_t> want = f.dims(per), got = f.dims(p);
    if (want.empty() || (got.size() == 2 && got[0] == want[0] && got[1] == 3)) return;
    std::string shape;
    for (std::size_t i = 0; i < got.size(); ++i) shape += (i ? " x " : "") + std::to_string(got[i]);
    bad(f, "dataset " + p + " has shape [" + shape + "], expected [" + std::to_string(want[0]) +
               " x 3]: one row per entry of " + per + " (" + std::to_string(want[0]) +
               "); the file is truncated or its snapshot belongs to another mesh");
  };
  rows_must_match(g + "/surface_positions", "/mesh/surface/nodes");
  std::size_t V = 0;
  auto sp = read_table<double>(f, g + "/surface_positions", 3, -1, &V);
  s.surface_positions = Eigen::Map<const MatX3r>(sp.data(), static_cast<Eigen::Index>(V), 3);
  if (with_nodes && f.exists(g + "/node_positions")) {
    rows_must_match(g + "/node_positions", "/mesh/nodes");
    std::size_t N = 0;
    auto np = read_table<double>(f, g + "/node_positions", 3, -1, &N);
    s.node_positions = Eigen::Map<const MatX3r>(np.data(), static_cast<Eigen::Index>(N), 3);
  }
  return s;
}

// ------------------------------------------------------------------------------ perturbation

namespace {

std::vector<double> rowmajor3(const Eigen::Matrix3d& m) {
  std::vector<double> r(9);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[static_cast<std::size_t>(3 * i + j)] = m(i, j);
  return r;
}

Eigen::Matrix3d matrix3(const File& f, const std::string& p) {
  auto v = read_table<double>(f, p, 3, 3, nullptr);
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = v[static_cast<std::size_t>(3 * i + j)];
  return m;
}

}  // namespace

void write_perturbation(File& f, const PerturbationRecord& p) {
  f.create_group("/perturbation");
  f.write("/perturbation/M", rowmajor3(p.M), {3, 3});
  f.write("/perturbation/M_inv", rowmajor3(p.M_inv), {3, 3});
  f.set_attr("/perturbation", "a", p.a);
  f.set_attr("/perturbation", "b", p.b);
}

bool has_perturbation(const File& f) { return f.exists("/perturbation/M_inv"); }

PerturbationRecord read_perturbation(const File& f) {
  PerturbationRecord p;
  p.M = matrix3(f, "/perturbation/M");
  p.M_inv = matrix3(f, "/perturbation/M_inv");
  p.a = f.attr_double("/perturbation", "a");
  p.b = f.attr_double("/perturbation", "b");
  return p;
}

// ------------------------------------------------------------------------------ XDMF

namespace {

// Shape of `p`, checked to be [n] (cols == 0) or [n x cols].
XdmfData xdmf_data(const File& f, const std::string& p, unsigned long long cols, bool integer) {
  std::vector<hsize_t> d = f.dims(p);
  bool ok = cols == 0 ? d.size() == 1 : (d.size() == 2 && d[1] == cols);
  if (!ok)
    bad(f, "dataset " + p + " has rank " + std::to_string(d.size()) + ", expected " +
               (cols ? "[n x " + std::to_string(cols) + "]" : std::string("[n]")));
  XdmfData x;
  x.dataset = p;
  x.dims.assign(d.begin(), d.end());
  x.integer = integer;
  return x;
}

}  // namespace

ResultXdmf result_xdmf(const File& f) {
  ResultXdmf out;
  const StoredMesh m = read_mesh_group(f);
  char buf[256];
  std::snprintf(buf, sizeof buf, "x = c + s x' with c = (%.17g, %.17g, %.17g), s = %.17g", m.norm.center.x(),
                m.norm.center.y(), m.norm.center.z(), m.norm.scale);
  out.comment = std::string("cortexfold ") + kVersion + ": XDMF 3 view of " + f.path().filename().string() +
                "; positions in normalised units x' (input units: " + buf +
                ", /mesh/normalization; docs/hdf5-schema.md); time = model time";
  const XdmfData tets = xdmf_data(f, "/mesh/tets", 4, true);
  const XdmfData domain = xdmf_data(f, "/mesh/tet_domain", 0, true);
  const auto steps = list_snapshots(f);
  XdmfEntity surface{"surface", {}, {}}, volume{"volume", {}, {}};
  const bool with_surface = has_surface_group(f);
  const XdmfData tri = with_surface ? xdmf_data(f, "/mesh/surface/triangles_local", 3, true) : XdmfData{};
  for (std::int64_t step : steps) {
    const std::string g = snapshot_group_name(step);
    const double t = f.attr_double(g, "t");
    if (with_surface) {
      XdmfGrid s;
      s.topology = tri;
      s.geometry = xdmf_data(f, g + "/surface_positions", 3, false);
      const std::string tex = "/analysis" + g.substr(std::string("/snapshots").size()) + "/textures";
      if (f.exists(tex)) {
        for (const std::string& name : f.list(tex)) {
          const std::vector<hsize_t> d = f.dims(tex + "/" + name);
          if (d.size() == 1 && d[0] == s.geometry.dims[0])
            s.attributes.push_back({name, false, xdmf_data(f, tex + "/" + name, 0, false)});
        }
      }
      surface.times.push_back(t);
      surface.steps.push_back(std::move(s));
    }
    if (f.exists(g + "/node_positions")) {
      XdmfGrid v;
      v.tetrahedra = true;
      v.topology = tets;
      v.geometry = xdmf_data(f, g + "/node_positions", 3, false);
      v.attributes.push_back({"tet_domain", true, domain});
      volume.times.push_back(t);
      volume.steps.push_back(std::move(v));
    }
  }
  if (steps.empty()) {
    XdmfGrid v;
    v.tetrahedra = true;
    v.topology = tets;
    v.geometry = xdmf_data(f, "/mesh/nodes", 3, false);
    v.attributes.push_back({"tet_domain", true, domain});
    volume.times.push_back(0.0);
    volume.steps.push_back(std::move(v));
  }
  if (!surface.steps.empty()) out.entities.push_back(std::move(surface));
  if (!volume.steps.empty()) out.entities.push_back(std::move(volume));
  return out;
}

// ------------------------------------------------------------------------------ run identity

void write_run_identity(File& f, const RunIdentityRecord& id) {
  f.set_attr("/", "run_hash", id.hash);
  f.set_attr("/", "run_identity", id.json);
}

std::optional<RunIdentityRecord> read_run_identity(const File& f) {
  if (!f.has_attr("/", "run_hash")) return std::nullopt;
  if (!f.has_attr("/", "run_identity"))
    throw DataError("h5-schema", f.path().string() + ": has the attribute run_hash but not run_identity");
  return RunIdentityRecord{f.attr_string("/", "run_hash"), f.attr_string("/", "run_identity")};
}

std::optional<std::string> read_run_hash(const File& f) {
  if (!f.has_attr("/", "run_hash")) return std::nullopt;
  return f.attr_string("/", "run_hash");
}

// ------------------------------------------------------------------------------ arrays

std::vector<double> to_std_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

Eigen::VectorXd read_vector(const File& f, const std::string& path) {
  std::vector<hsize_t> d;
  std::vector<double> v = f.read_double(path, &d);
  if (d.size() != 1) throw DataError("h5-schema", f.path().string() + ": dataset " + path + " is not one-dimensional");
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

namespace {

template <class T>
std::vector<T> with_count(const File& f, const std::string& path, std::vector<T> v, std::size_t n,
                          const std::string& note) {
  if (v.size() != n)
    throw DataError("h5-schema", f.path().string() + ": " + path + " has " + std::to_string(v.size()) +
                                     " values, expected " + std::to_string(n) + note);
  return v;
}

}  // namespace

std::vector<double> read_double_n(const File& f, const std::string& path, std::size_t n, const std::string& note) {
  return with_count(f, path, f.read_double(path), n, note);
}

std::vector<std::int32_t> read_int32_n(const File& f, const std::string& path, std::size_t n, const std::string& note) {
  return with_count(f, path, f.read_int32(path), n, note);
}

}  // namespace cf::h5
