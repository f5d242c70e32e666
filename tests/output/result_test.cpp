// The result file kind (host/output/result.hpp): write_result then read_result gives back every
// section bit for bit, the objects sit at the paths docs/hdf5-schema.md §2 names, and the
// independent checker (scripts/h5check.py schema) accepts the file.
#include "host/output/result.hpp"

#include <Eigen/LU>
#include <cmath>
#include <cstring>
#include <limits>

#include "h5check_util.hpp"
#include "host/core/error.hpp"
#include "testutil.hpp"

namespace fs = std::filesystem;
using namespace cf;
using cf::h5::File;

namespace {

template <class M>
bool bit_equal(const M& a, const M& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(), sizeof(typename M::Scalar) * a.size()) == 0);
}

bool bit_equal_d(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// One positive tet (0,1,2,3) and its four outward boundary triangles; surface vertices in a
// permuted order (surface vertex k = node surf_to_node[k]).
struct OneTet {
  TetMesh mesh;
  TetSurface surface;
  Normalization norm;
  OneTet() {
    mesh.nodes.resize(4, 3);
    mesh.nodes << 0.0, 0.0, 0.0, 1.0 + std::ldexp(1.0, -52), 0.0, 0.0, 0.0, 1.0 / 3.0, 0.0, 0.0, 0.0, -1e-300 + 1.0;
    mesh.tets.resize(1, 4);
    mesh.tets << 0, 1, 2, 3;
    mesh.tet_domain = {7};
    mesh.node_input_id = {3, 1, 0, 2};
    mesh.tet_input_id = {0};
    mesh.source = "one tet";
    surface.surf_to_node = {NodeId(2), NodeId(0), NodeId(3), NodeId(1)};
    const int n2s[4] = {1, 3, 0, 2};
    const int tris[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    surface.surface.F.resize(4, 3);
    for (int f = 0; f < 4; ++f)
      for (int k = 0; k < 3; ++k) surface.surface.F(f, k) = n2s[tris[f][k]];
    surface.surface.V.resize(4, 3);
    surface.face_tet = {TetId(0), TetId(0), TetId(0), TetId(0)};
    norm.center = Eigen::Vector3d(1.5, -2.0 / 3.0, 1e5);
    norm.scale = 0.1;
  }
};

h5::SnapshotRecord snapshot(std::int64_t step, bool with_nodes) {
  h5::SnapshotRecord s;
  s.step = step;
  s.dt = 1.0 / 4096;
  s.t = static_cast<double>(step) * s.dt;
  s.alpha = 0.1 * static_cast<double>(step);
  s.H = 0.042 - 1e-5 * static_cast<double>(step);
  s.elastic_energy = std::numeric_limits<double>::denorm_min();
  s.kinetic_energy = 1.0 / 7.0;
  s.inverted = step % 3;
  s.area = 12.25;
  s.volume = 4.1;
  s.gi = 1.0 + 1e-16 * static_cast<double>(step);
  s.surface_positions.resize(4, 3);
  for (Eigen::Index i = 0; i < 12; ++i) s.surface_positions.data()[i] = std::sqrt(static_cast<double>(i + step));
  if (with_nodes) s.node_positions = s.surface_positions * 2.0;
  return s;
}

h5::ResultHeader header() {
  h5::ResultHeader h;
  h.command_line = "cortexfold simulate one.mesh --out r.h5 --perturb 1.05,0.95";
  h.omp_threads = 3;
  h.config = {"[growth]\nalpha1 = 1.829\n", R"({"growth":{"alpha1":1.829}})"};
  h.perturbation.a = 1.05;
  h.perturbation.b = 0.95;
  h.perturbation.M = Eigen::Vector3d(1.05, 0.95, 1.0 / (1.05 * 0.95)).asDiagonal();
  h.perturbation.M_inv = h.perturbation.M.inverse();
  h.total_steps = 200;
  return h;
}

fs::path write_sample(const std::string& name) {
  const fs::path p = cf::test::scratch_dir(name) / "r.h5";
  OneTet t;
  File f = File::create(p);
  h5::write_result(f, header(), t.mesh, t.norm, t.surface,
                   {snapshot(0, true), snapshot(100, false), snapshot(200, true)});
  f.commit();
  return p;
}

}  // namespace

TEST(H5Result, EverySectionRoundTripsBitExactly) {
  const fs::path p = write_sample("result_roundtrip");
  const OneTet t;
  const h5::ResultHeader h = header();
  const h5::ResultRecord r = h5::read_result(File::open_read(p));
  EXPECT_EQ(r.header.command_line, h.command_line);
  EXPECT_EQ(r.header.omp_threads, 3);
  EXPECT_EQ(r.provenance.command_line, h.command_line);
  EXPECT_EQ(r.header.config.toml, h.config.toml);
  EXPECT_EQ(r.header.config.json, h.config.json);
  EXPECT_EQ(r.header.total_steps, 200);
  EXPECT_TRUE(bit_equal_d(r.header.perturbation.a, 1.05));
  EXPECT_TRUE(bit_equal_d(r.header.perturbation.b, 0.95));
  EXPECT_TRUE(bit_equal(r.header.perturbation.M, h.perturbation.M));
  EXPECT_TRUE(bit_equal(r.header.perturbation.M_inv, h.perturbation.M_inv));
  EXPECT_TRUE(bit_equal(r.mesh.mesh.nodes, t.mesh.nodes));
  EXPECT_TRUE(bit_equal(r.mesh.mesh.tets, t.mesh.tets));
  EXPECT_EQ(r.mesh.mesh.node_input_id, t.mesh.node_input_id);
  EXPECT_EQ(r.mesh.mesh.tet_domain, t.mesh.tet_domain);
  EXPECT_EQ(r.mesh.mesh.source, "one tet");
  EXPECT_TRUE(bit_equal_d(r.mesh.norm.scale, 0.1));
  EXPECT_TRUE(bit_equal_d(r.mesh.norm.center.y(), -2.0 / 3.0));
  ASSERT_EQ(r.surface.surf_to_node.size(), 4u);
  EXPECT_EQ(r.surface.surf_to_node[0].v, 2);
  EXPECT_TRUE(bit_equal(r.surface.triangles_local, t.surface.surface.F));
  ASSERT_EQ(r.snapshots.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const h5::SnapshotRecord w = snapshot(static_cast<std::int64_t>(100 * i), i != 1), &g = r.snapshots[i];
    EXPECT_EQ(g.step, w.step);
    EXPECT_TRUE(bit_equal_d(g.t, w.t));
    EXPECT_TRUE(bit_equal_d(g.elastic_energy, w.elastic_energy));
    EXPECT_TRUE(bit_equal_d(g.gi, w.gi));
    EXPECT_EQ(g.inverted, w.inverted);
    EXPECT_TRUE(bit_equal(g.surface_positions, w.surface_positions));
    EXPECT_TRUE(bit_equal(g.node_positions, w.node_positions));
  }
}

TEST(H5Result, ObjectsSitAtTheDocumentedPaths) {
  const fs::path p = write_sample("result_paths");
  const File f = File::open_read(p);
  for (const char* obj :
       {"/config/toml", "/config/json", "/mesh/nodes", "/mesh/surface/triangles_local", "/perturbation/M",
        "/perturbation/M_inv", "/snapshots/000100/surface_positions", "/snapshots/000200/node_positions"})
    EXPECT_TRUE(f.exists(obj)) << obj;
  EXPECT_FALSE(f.exists("/snapshots/000100/node_positions"));
  EXPECT_EQ(f.dims("/perturbation/M"), (std::vector<hsize_t>{3, 3}));
  EXPECT_EQ(f.read_double("/perturbation/M")[8], 1.0 / (1.05 * 0.95));  // row-major diag(a, b, 1/(ab))
  EXPECT_EQ(f.attr_double("/perturbation", "a"), 1.05);
  EXPECT_EQ(f.attr_int("/", "total_steps"), 200);
  EXPECT_EQ(f.attr_int("/", "omp_threads"), 3);
}

TEST(H5Result, IndependentCheckerAcceptsIt) {
  if (!cf::test::have_h5check()) GTEST_SKIP() << "/usr/bin/python3 with h5py or scripts/h5check.py absent";
  const fs::path p = write_sample("result_h5check");
  std::string out;
  EXPECT_EQ(cf::test::h5check_schema(p, &out), 0) << out;
  EXPECT_NE(out.find("kind result"), std::string::npos) << out;
}

TEST(H5Result, FileWithoutPerturbationIsRefusedNamingIt) {
  const fs::path p = cf::test::scratch_dir("result_noperturb") / "r.h5";
  const OneTet t;
  {
    File f = File::create(p);
    h5::write_provenance(f, "x", 1);
    h5::write_config(f, "", "{}");
    h5::write_mesh_group(f, t.mesh, t.norm, &t.surface);
    f.commit();
  }
  try {
    h5::read_result(File::open_read(p));
    FAIL() << "no DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("/perturbation/M"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
  }
}

TEST(H5Result, RunIdentityRoundTripsAndIsAbsentWhenNotGiven) {
  const fs::path p = cf::test::scratch_dir("result_identity") / "r.h5";
  const OneTet t;
  h5::ResultHeader h = header();
  h.identity = h5::RunIdentityRecord{"0123456789abcdef", R"({"run.steps":"200"})"};
  {
    File f = File::create(p);
    h5::write_result(f, h, t.mesh, t.norm, t.surface, {snapshot(0, false)});
    f.commit();
  }
  const File f = File::open_read(p);
  EXPECT_EQ(h5::read_result(f).header.identity, h.identity);
  EXPECT_EQ(f.attr_string("/", "run_hash"), "0123456789abcdef");
  EXPECT_EQ(f.attr_string("/", "run_identity"), R"({"run.steps":"200"})");
  const File plain = File::open_read(write_sample("result_no_identity"));
  EXPECT_FALSE(h5::read_result(plain).header.identity.has_value());
  EXPECT_FALSE(plain.has_attr("/", "run_hash"));
}
