// Schema writers/readers: provenance, config, mesh group (bit-exact round trip on a hand-made
// mesh), snapshots.
#include "host/output/schema.hpp"

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <ctime>
#include <limits>
#include <regex>
#include <string>
#include <vector>

#include "cortexfold/version.hpp"
#include "h5check_util.hpp"
#include "host/core/error.hpp"
#include "host/io/mesh_io.hpp"
#include "testutil.hpp"

namespace fs = std::filesystem;
using namespace cf;
using cf::h5::File;

namespace {
using cf::test::same_bits;

// Two positive tets glued on triangle (0,1,2): apex 3 above, apex 4 below. Coordinates are
// awkward doubles on purpose; ids are permuted as after a locality reordering.
TetMesh bipyramid() {
  TetMesh m;
  m.nodes.resize(5, 3);
  m.nodes << 0.0, -0.0, 1.0 / 3.0,                          //
      1.0 + std::ldexp(1.0, -52), 0.0, 1e-300,              //
      0.1, 0.7, std::numeric_limits<double>::denorm_min(),  //
      0.2, 0.3, 1.0,                                        //
      0.2, 0.3, -1.0;
  m.tets.resize(2, 4);
  m.tets << 0, 1, 2, 3,  //
      0, 2, 1, 4;
  m.tet_domain = {1, 2};
  m.node_input_id = {4, 2, 0, 1, 3};
  m.tet_input_id = {1, 0};
  m.source = "hand-made bipyramid (\xC2\xB5m)";
  return m;
}

// Its boundary, built by hand (independent of extract_surface): surface vertices in a
// permuted order, triangles in surface-vertex indices.
TetSurface bipyramid_surface() {
  TetSurface s;
  s.surf_to_node = {NodeId(3), NodeId(0), NodeId(4), NodeId(1), NodeId(2)};
  // node -> surface vertex: 0->1, 1->3, 2->4, 3->0, 4->2
  const int n2s[5] = {1, 3, 4, 0, 2};
  const int tris_nodes[6][3] = {{0, 1, 3}, {1, 2, 3}, {2, 0, 3}, {0, 4, 1}, {1, 4, 2}, {2, 4, 0}};
  s.surface.F.resize(6, 3);
  for (int f = 0; f < 6; ++f)
    for (int k = 0; k < 3; ++k) s.surface.F(f, k) = n2s[tris_nodes[f][k]];
  s.surface.V.resize(5, 3);
  s.face_tet = {TetId(0), TetId(0), TetId(0), TetId(1), TetId(1), TetId(1)};
  return s;
}

Normalization some_normalization() {
  Normalization n;
  n.center = Eigen::Vector3d(12.5, -3.0 / 7.0, 1e6);
  n.scale = 41.000000000000007;
  return n;
}

}  // namespace

TEST(H5Schema, ProvenanceRecordsVersionHostTimeThreadsAndCommand) {
  auto dir = cf::test::scratch_dir("schema_prov");
  const fs::path p = dir / "p.h5";
  const std::string cmd = "cortexfold simulate --mesh brain.mesh --out p.h5 --set growth.alpha=4";
  const std::time_t before = std::time(nullptr);
  {
    File f = File::create(p);
    h5::write_provenance(f, cmd, 2);
    f.commit();
  }
  const std::time_t after = std::time(nullptr);
  File r = File::open_read(p);
  EXPECT_EQ(r.attr_string("/", "version"), kVersion);
  EXPECT_EQ(r.attr_string("/", "git_hash"), kGitHash);
  EXPECT_EQ(r.attr_string("/", "command_line"), cmd);
  EXPECT_EQ(r.attr_int("/", "omp_threads"), 2);
  EXPECT_EQ(r.attr_string("/", "hdf5_version"), "1.10.8");
  char host[256] = {0};
  ASSERT_EQ(::gethostname(host, sizeof host - 1), 0);
  EXPECT_EQ(r.attr_string("/", "host"), host);
  const std::string t = r.attr_string("/", "created_utc");
  std::smatch m;
  ASSERT_TRUE(std::regex_match(t, m, std::regex(R"((\d{4})-(\d\d)-(\d\d)T(\d\d):(\d\d):(\d\d)Z)"))) << t;
  std::tm tm{};
  tm.tm_year = std::stoi(m[1]) - 1900;
  tm.tm_mon = std::stoi(m[2]) - 1;
  tm.tm_mday = std::stoi(m[3]);
  tm.tm_hour = std::stoi(m[4]);
  tm.tm_min = std::stoi(m[5]);
  tm.tm_sec = std::stoi(m[6]);
  const std::time_t written = timegm(&tm);
  EXPECT_GE(written, before);
  EXPECT_LE(written, after);
}

TEST(H5Schema, ConfigTextRoundTrips) {
  auto dir = cf::test::scratch_dir("schema_config");
  const fs::path p = dir / "c.h5";
  const std::string toml = "# growth\n[growth]\nalpha = 4.0   # \xCE\xB1\n[mesh]\npath = \"br\xC3\xA4in.mesh\"\n";
  const std::string json = R"({"growth":{"alpha":4.0,"H0":0.041},"mesh":{"path":"brain.mesh"}})";
  {
    File f = File::create(p);
    h5::write_config(f, toml, json);
    f.commit();
  }
  File r = File::open_read(p);
  h5::ConfigText c = h5::read_config(r);
  EXPECT_EQ(c.toml, toml);
  EXPECT_EQ(c.json, json);
  EXPECT_EQ(r.read_string("/config/toml"), toml);
}

TEST(H5Schema, MeshGroupRoundTripsBitExactly) {
  auto dir = cf::test::scratch_dir("schema_mesh");
  const fs::path p = dir / "m.h5";
  const TetMesh mesh = bipyramid();
  const TetSurface surf = bipyramid_surface();
  const Normalization norm = some_normalization();
  {
    File f = File::create(p);
    h5::write_mesh_group(f, mesh, norm, &surf);
    f.commit();
  }
  File r = File::open_read(p);
  h5::StoredMesh s = h5::read_mesh_group(r);
  EXPECT_TRUE(same_bits(s.mesh.nodes, mesh.nodes));
  EXPECT_TRUE(same_bits(s.mesh.tets, mesh.tets));
  EXPECT_EQ(s.mesh.tet_domain, mesh.tet_domain);
  EXPECT_EQ(s.mesh.node_input_id, mesh.node_input_id);
  EXPECT_EQ(s.mesh.tet_input_id, mesh.tet_input_id);
  EXPECT_EQ(s.mesh.source, mesh.source);
  EXPECT_TRUE(s.mesh.file_triangles.size() == 0);
  EXPECT_EQ(std::memcmp(s.norm.center.data(), norm.center.data(), 3 * sizeof(double)), 0);
  EXPECT_EQ(s.norm.scale, norm.scale);

  ASSERT_TRUE(h5::has_surface_group(r));
  h5::StoredSurface ss = h5::read_surface_group(r);
  EXPECT_EQ(ss.surf_to_node, surf.surf_to_node);
  EXPECT_TRUE(same_bits(ss.triangles_local, surf.surface.F));
  EXPECT_EQ(ss.face_tet, surf.face_tet);
  // triangles (volume nodes) = surf_to_node[triangles_local], e.g. the first face (0,1,3).
  ASSERT_EQ(ss.triangles.rows(), 6);
  EXPECT_EQ(ss.triangles(0, 0), 0);
  EXPECT_EQ(ss.triangles(0, 1), 1);
  EXPECT_EQ(ss.triangles(0, 2), 3);
  for (int f = 0; f < 6; ++f)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(ss.triangles(f, k), surf.surf_to_node[surf.surface.F(f, k)].v);

  // Stored types and shapes, read with the raw C API.
  auto type_is = [&](const char* ds, hid_t want) {
    hid_t d = H5Dopen2(r.id(), ds, H5P_DEFAULT);
    hid_t t = H5Dget_type(d);
    bool eq = H5Tequal(t, want) > 0;
    H5Tclose(t);
    H5Dclose(d);
    return eq;
  };
  EXPECT_TRUE(type_is("/mesh/nodes", H5T_IEEE_F64LE));
  for (const char* ds : {"/mesh/tets", "/mesh/node_input_id", "/mesh/tet_input_id", "/mesh/tet_domain",
                         "/mesh/surface/triangles", "/mesh/surface/triangles_local", "/mesh/surface/nodes"}) {
    EXPECT_TRUE(type_is(ds, H5T_STD_I32LE)) << ds;
  }
  EXPECT_EQ(r.dims("/mesh/nodes"), (std::vector<hsize_t>{5, 3}));
  EXPECT_EQ(r.dims("/mesh/tets"), (std::vector<hsize_t>{2, 4}));
  EXPECT_EQ(r.dims("/mesh/surface/triangles"), (std::vector<hsize_t>{6, 3}));
  EXPECT_EQ(r.dims("/mesh/surface/nodes"), (std::vector<hsize_t>{5}));
  EXPECT_EQ(r.dims("/mesh/normalization/center"), (std::vector<hsize_t>{3}));
}

TEST(H5Schema, MeshGroupWithoutSurface) {
  auto dir = cf::test::scratch_dir("schema_mesh_nosurf");
  const fs::path p = dir / "m.h5";
  {
    File f = File::create(p);
    h5::write_mesh_group(f, bipyramid(), Normalization{}, nullptr);
    f.commit();
  }
  File r = File::open_read(p);
  EXPECT_FALSE(h5::has_surface_group(r));
  EXPECT_THROW(h5::read_surface_group(r), DataError);
  EXPECT_EQ(h5::read_mesh_group(r).norm.scale, 1.0);
}

TEST(H5Schema, WriteMeshGroupRejectsInconsistentArrays) {
  auto dir = cf::test::scratch_dir("schema_mesh_bad_write");
  File f = File::create(dir / "m.h5");
  TetMesh m = bipyramid();
  m.node_input_id.pop_back();
  EXPECT_THROW(h5::write_mesh_group(f, m, Normalization{}, nullptr), std::invalid_argument);
  m = bipyramid();
  m.tets(1, 3) = 5;
  EXPECT_THROW(h5::write_mesh_group(f, m, Normalization{}, nullptr), std::invalid_argument);
  TetSurface s = bipyramid_surface();
  s.surface.F(2, 1) = 5;  // surface vertex 5 does not exist
  EXPECT_THROW(h5::write_mesh_group(f, bipyramid(), Normalization{}, &s), std::invalid_argument);
}

TEST(H5Schema, ReadMeshGroupRejectsOutOfRangeAndMisshapenData) {
  auto dir = cf::test::scratch_dir("schema_mesh_bad_read");
  const fs::path p = dir / "m.h5";
  {
    File f = File::create(p);
    h5::write_mesh_group(f, bipyramid(), Normalization{}, nullptr);
    f.write("/mesh/tets", std::vector<std::int32_t>{0, 1, 2, 3, 0, 2, 1, 9}, {2, 4});  // node 9 of 5
    f.commit();
  }
  try {
    h5::read_mesh_group(File::open_read(p));
    FAIL();
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), "h5-schema");
    EXPECT_NE(std::string(e.what()).find("/mesh/tets entry 7 = 9"), std::string::npos) << e.what();
  }
  {
    File u = File::open_update(p);
    u.write("/mesh/tets", std::vector<std::int32_t>{0, 1, 2, 3, 0, 2, 1, 4}, {2, 4});
    u.write("/mesh/tet_domain", std::vector<std::int32_t>{1, 1, 1}, {3});
    u.commit();
  }
  try {
    h5::read_mesh_group(File::open_read(p));
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("/mesh/tet_domain has shape [3], expected [2]"), std::string::npos)
        << e.what();
  }
}

TEST(H5Schema, SnapshotsRoundTripAndListNumerically) {
  auto dir = cf::test::scratch_dir("schema_snap");
  const fs::path p = dir / "s.h5";
  const TetMesh mesh = bipyramid();
  const TetSurface surf = bipyramid_surface();
  std::vector<h5::SnapshotRecord> recs;
  for (std::int64_t step : {9000, 0, 500, 1234567}) {
    h5::SnapshotRecord s;
    s.step = step;
    s.dt = 2.2360679774997898e-05;
    s.t = static_cast<double>(step) * s.dt;
    s.alpha = 4.0 * s.t;
    s.H = 0.041 + 0.01 * s.t;
    s.elastic_energy = 1e-3 * static_cast<double>(step) + 1.0 / 3.0;
    s.kinetic_energy = std::ldexp(1.0, -60);
    s.inverted = step % 7;
    s.area = 12.566370614359172;
    s.volume = 4.1887902047863905;
    s.gi = 1.0 + 1e-16 * static_cast<double>(step);
    s.surface_positions.resize(5, 3);
    for (int i = 0; i < 5; ++i)
      for (int k = 0; k < 3; ++k) s.surface_positions(i, k) = std::sin(1.0 + static_cast<double>(step + 3 * i + k));
    if (step == 500) s.node_positions = mesh.nodes * 1.5;
    recs.push_back(s);
  }
  {
    File f = File::create(p);
    h5::write_mesh_group(f, mesh, Normalization{}, &surf);
    for (const auto& s : recs) h5::write_snapshot(f, s);
    h5::SnapshotRecord wrong = recs[0];
    wrong.surface_positions.resize(4, 3);
    EXPECT_THROW(h5::write_snapshot(f, wrong), std::invalid_argument);
    wrong = recs[0];
    wrong.node_positions.resize(3, 3);
    EXPECT_THROW(h5::write_snapshot(f, wrong), std::invalid_argument);
    f.commit();
  }
  EXPECT_EQ(h5::snapshot_group_name(500), "/snapshots/000500");
  EXPECT_EQ(h5::snapshot_group_name(1234567), "/snapshots/1234567");
  File r = File::open_read(p);
  EXPECT_EQ(h5::list_snapshots(r), (std::vector<std::int64_t>{0, 500, 9000, 1234567}));
  EXPECT_TRUE(r.exists("/snapshots/009000/surface_positions"));
  for (const auto& w : recs) {
    h5::SnapshotRecord s = h5::read_snapshot(r, w.step);
    EXPECT_EQ(s.step, w.step);
    EXPECT_EQ(s.t, w.t);
    EXPECT_EQ(s.dt, w.dt);
    EXPECT_EQ(s.alpha, w.alpha);
    EXPECT_EQ(s.H, w.H);
    EXPECT_EQ(s.elastic_energy, w.elastic_energy);
    EXPECT_EQ(s.kinetic_energy, w.kinetic_energy);
    EXPECT_EQ(s.inverted, w.inverted);
    EXPECT_EQ(s.area, w.area);
    EXPECT_EQ(s.volume, w.volume);
    EXPECT_EQ(s.gi, w.gi);
    EXPECT_TRUE(same_bits(s.surface_positions, w.surface_positions)) << w.step;
    EXPECT_TRUE(same_bits(s.node_positions, w.node_positions)) << w.step;
  }
  EXPECT_EQ(h5::read_snapshot(r, 500, false).node_positions.rows(), 0);
  try {
    h5::read_snapshot(r, 42);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("steps stored: 0 500 9000 1234567"), std::string::npos) << e.what();
  }
}

TEST(H5Schema, FileWithoutSnapshotsListsNone) {
  auto dir = cf::test::scratch_dir("schema_nosnap");
  File f = File::create(dir / "e.h5");
  EXPECT_TRUE(h5::list_snapshots(f).empty());
  EXPECT_THROW(h5::read_snapshot(f, 0), DataError);
}

// Real mesh (read-only shared data): the whole mesh group of the dHCP fetal brain round-trips
// bit-exactly, with the counts the data README states.
TEST(H5Schema, RealBrainMeshGroupRoundTrips) {
  CF_REQUIRE_SHARED(path, "dhcp_fetal_brain.mesh");
  TetMesh m = load_tet_mesh(path);
  const Normalization n = normalize_mesh(m);
  const TetSurface s = extract_surface(m);
  auto dir = cf::test::scratch_dir("schema_real");
  const fs::path p = dir / "brain.h5";
  {
    File f = File::create(p);
    h5::write_mesh_group(f, m, n, &s);
    h5::SnapshotRecord r;
    r.surface_positions = s.surface.V;
    h5::write_snapshot(f, r);
    f.commit();
  }
  File r = File::open_read(p);
  h5::StoredMesh back = h5::read_mesh_group(r);
  EXPECT_EQ(back.mesh.num_nodes(), 4204);
  EXPECT_EQ(back.mesh.num_tets(), 20204);
  EXPECT_TRUE(same_bits(back.mesh.nodes, m.nodes));
  EXPECT_TRUE(same_bits(back.mesh.tets, m.tets));
  EXPECT_EQ(back.mesh.node_input_id, m.node_input_id);
  EXPECT_EQ(back.norm.scale, n.scale);
  h5::StoredSurface ss = h5::read_surface_group(r);
  EXPECT_EQ(ss.surf_to_node.size(), 1431u);
  EXPECT_EQ(ss.triangles.rows(), 2858);
  // Snapshot surface rows are the volume nodes listed in /mesh/surface/nodes.
  h5::SnapshotRecord snap = h5::read_snapshot(r, 0);
  for (std::size_t k = 0; k < ss.surf_to_node.size(); ++k) {
    ASSERT_EQ(snap.surface_positions.row(static_cast<Eigen::Index>(k)), back.mesh.nodes.row(ss.surf_to_node[k].v)) << k;
  }
}

TEST(H5Schema, RunIdentityRoundTripsAsTwoRootAttributes) {
  const fs::path dir = cf::test::scratch_dir("schema_run_identity");
  const h5::RunIdentityRecord id{"00c0ffee12345678", R"({"code.version":"1.0","run.steps":"10"})"};
  {
    File f = File::create(dir / "id.h5");
    h5::write_run_identity(f, id);
    f.commit();
  }
  const File f = File::open_read(dir / "id.h5");
  EXPECT_EQ(h5::read_run_identity(f), id);
  EXPECT_EQ(h5::read_run_hash(f), id.hash);
  EXPECT_EQ(f.attr_string("/", "run_hash"), id.hash);
  EXPECT_EQ(f.attr_string("/", "run_identity"), id.json);
  {
    File g = File::create(dir / "none.h5");
    g.commit();
  }
  EXPECT_FALSE(h5::read_run_identity(File::open_read(dir / "none.h5")).has_value());
  EXPECT_FALSE(h5::read_run_hash(File::open_read(dir / "none.h5")).has_value());
}

TEST(H5Schema, RunHashWithoutRunIdentityIsRefusedNamingTheFile) {
  const fs::path p = cf::test::scratch_dir("schema_run_hash_only") / "half.h5";
  {
    File f = File::create(p);
    f.set_attr("/", "run_hash", std::string("00c0ffee12345678"));
    f.commit();
  }
  const File f = File::open_read(p);
  EXPECT_EQ(h5::read_run_hash(f), "00c0ffee12345678");
  try {
    h5::read_run_identity(f);
    FAIL() << "no DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find(p.string() + ": has the attribute run_hash but not run_identity"),
              std::string::npos)
        << e.what();
  }
}

TEST(H5Schema, CountedReadsNameTheDatasetAndBothCounts) {
  const fs::path p = cf::test::scratch_dir("schema_counted") / "c.h5";
  {
    File f = File::create(p);
    f.write("/d", std::vector<double>{1.5, -0.0, 3.0}, {3});
    f.write("/i", std::vector<std::int32_t>{4, 5, 6, 7, 8, 9}, {2, 3});
    f.commit();
  }
  const File f = File::open_read(p);
  EXPECT_EQ(h5::read_double_n(f, "/d", 3), (std::vector<double>{1.5, -0.0, 3.0}));
  EXPECT_EQ(h5::read_int32_n(f, "/i", 6), (std::vector<std::int32_t>{4, 5, 6, 7, 8, 9}));
  try {
    h5::read_double_n(f, "/d", 4, " (one per step)");
    FAIL() << "no DataError";
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), "h5-schema");
    EXPECT_NE(std::string(e.what()).find(p.string() + ": /d has 3 values, expected 4 (one per step)"),
              std::string::npos)
        << e.what();
  }
  try {
    h5::read_int32_n(f, "/i", 3);
    FAIL() << "no DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find(": /i has 6 values, expected 3"), std::string::npos) << e.what();
  }
}
