// XDMF sidecar (h5::result_xdmf written by cf::write_xdmf): well-formed XDMF 3 (checked by
// /usr/bin/python3 xml.etree through scripts/h5check.py: one temporal collection per entity,
// grid names stable across steps) whose every DataItem names an existing dataset with the
// stated shape and dtype (h5py; skipped when h5py is absent). Also the h5py schema check of a
// full file, and ParaView's reader when installed: the surface and the volume deform.
#include "host/io/xdmf.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cortexfold/version.hpp"
#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"
#include "host/output/schema.hpp"
#include "testutil.hpp"

namespace fs = std::filesystem;
using namespace cf;
using cf::h5::File;

namespace {

const char* kPython = "/usr/bin/python3";

fs::path h5check_script() {
  // ctest sets CORTEXFOLD_SOURCE_DIR; the configured source folder is the fallback.
  const char* src = std::getenv("CORTEXFOLD_SOURCE_DIR");
  return fs::path(src ? src : cf::kSourceDir) / "scripts" / "h5check.py";
}

// Runs h5check.py MODE FILE [extra]; returns its exit code, output in *out.
int run_h5check(const std::string& mode, const fs::path& file, const std::string& extra, std::string* out) {
  const fs::path log = file.parent_path() / ("h5check-" + mode + ".log");
  const std::string cmd = std::string(kPython) + " '" + h5check_script().string() + "' " + mode + " '" + file.string() +
                          "' " + extra + " > '" + log.string() + "' 2>&1";
  int status = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  *out = ss.str();
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void write_sidecar(const fs::path& h5, const fs::path& xdmf) {
  const h5::ResultXdmf view = h5::result_xdmf(File::open_read(h5));
  cf::write_xdmf(xdmf, h5, view.entities, view.comment);
}

bool have_python() { return fs::exists(kPython) && fs::exists(h5check_script()); }

// A 2-tet mesh (nodes 0..4) with its hand-built boundary and snapshots k = 0, 1, ..: surface
// scaled by 1 + 0.1 k, all nodes (as simulate --snapshot-nodes stores them) by 1 + 0.05 k.
struct Fixture {
  fs::path h5, xdmf;
  std::vector<double> times;
};

Fixture make_run(const std::string& name, bool with_surface, int n_snapshots) {
  Fixture fx;
  auto dir = cf::test::scratch_dir(name);
  fx.h5 = dir / "run.h5";
  fx.xdmf = dir / "run.xdmf";
  TetMesh m;
  m.nodes.resize(5, 3);
  m.nodes << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1;
  m.tets.resize(2, 4);
  m.tets << 0, 1, 2, 3, 0, 2, 1, 4;
  m.tet_domain = {1, 1};
  m.node_input_id = {0, 1, 2, 3, 4};
  m.tet_input_id = {0, 1};
  m.source = "test fan";
  TetSurface s;
  s.surf_to_node = {NodeId(0), NodeId(1), NodeId(2), NodeId(3), NodeId(4)};
  s.surface.F.resize(6, 3);
  s.surface.F << 0, 1, 3, 1, 2, 3, 2, 0, 3, 0, 4, 1, 1, 4, 2, 2, 4, 0;
  File f = File::create(fx.h5);
  h5::write_provenance(f, "test", 2);
  h5::write_mesh_group(f, m, Normalization{}, with_surface ? &s : nullptr);
  for (int k = 0; k < n_snapshots; ++k) {
    h5::SnapshotRecord r;
    r.step = 500 * k;
    r.dt = 2.2360679774997898e-05;
    r.t = static_cast<double>(r.step) * r.dt;
    r.surface_positions = m.nodes * (1.0 + 0.1 * k);
    r.node_positions = m.nodes * (1.0 + 0.05 * k);
    h5::write_snapshot(f, r);
    fx.times.push_back(r.t);
  }
  f.commit();
  write_sidecar(fx.h5, fx.xdmf);
  return fx;
}

std::string times_arg(const std::vector<double>& t) {
  std::string s = "--times ";
  char buf[40];
  for (std::size_t i = 0; i < t.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.17g", t[i]);
    s += (i ? "," : "") + std::string(buf);
  }
  return s;
}

}  // namespace

TEST(Xdmf, IsWellFormedXdmf3WithTemporalSurfaceCollection) {
  if (!have_python()) GTEST_SKIP() << "/usr/bin/python3 or scripts/h5check.py absent";
  Fixture fx = make_run("xdmf_xml", true, 3);
  ASSERT_TRUE(fs::exists(fx.xdmf));
  EXPECT_FALSE(fs::exists(cf::temp_path_for(fx.xdmf)));
  std::string out;
  int rc = run_h5check("xml", fx.xdmf, times_arg(fx.times), &out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("3 time steps, 6 uniform grids"), std::string::npos) << out;
  // The HDF5 file is referenced relative to the XDMF's folder.
  std::ifstream in(fx.xdmf);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find(">run.h5:/mesh/surface/triangles_local<"), std::string::npos);
  EXPECT_NE(ss.str().find(">run.h5:/snapshots/001000/surface_positions<"), std::string::npos);
  // A wrong expectation is detected (the checker can fail).
  std::vector<double> wrong = fx.times;
  wrong[1] += 1e-9;
  EXPECT_EQ(run_h5check("xml", fx.xdmf, times_arg(wrong), &out), 1) << out;
}

TEST(Xdmf, EveryReferencedDatasetExistsWithStatedShape) {
  if (!have_python()) GTEST_SKIP() << "/usr/bin/python3 or scripts/h5check.py absent";
  Fixture fx = make_run("xdmf_data", true, 3);
  std::string out;
  int rc = run_h5check("xdmf", fx.xdmf, "", &out);
  if (rc == 77) GTEST_SKIP() << "h5py missing under /usr/bin/python3: " << out;
  EXPECT_EQ(rc, 0) << out;
  // Per step: 3 items of the volume grid (tets, node positions, tet_domain) + 2 of the surface.
  EXPECT_NE(out.find("15 data items"), std::string::npos) << out;
  rc = run_h5check("schema", fx.h5, "", &out);
  EXPECT_EQ(rc, 0) << out;
}

TEST(Xdmf, CheckerDetectsAShapeMismatch) {
  if (!have_python()) GTEST_SKIP() << "/usr/bin/python3 or scripts/h5check.py absent";
  Fixture fx = make_run("xdmf_mismatch", true, 1);
  // Overwrite a referenced dataset with another shape; the stale sidecar must be caught.
  {
    File u = File::open_update(fx.h5);
    u.write("/snapshots/000000/surface_positions", std::vector<double>(12, 0.0), {4, 3});
    u.commit();
  }
  std::string out;
  int rc = run_h5check("xdmf", fx.xdmf, "", &out);
  if (rc == 77) GTEST_SKIP() << out;
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("surface_positions has shape (4, 3), XDMF says (5, 3)"), std::string::npos) << out;
}

TEST(Xdmf, WithoutSurfaceOnlyTheVolumeGrid) {
  if (!have_python()) GTEST_SKIP() << "/usr/bin/python3 or scripts/h5check.py absent";
  Fixture fx = make_run("xdmf_nosurf", false, 2);
  std::string out;
  EXPECT_EQ(run_h5check("xml", fx.xdmf, "", &out), 0) << out;
  EXPECT_NE(out.find("2 time steps, 2 uniform grids"), std::string::npos) << out;
}

TEST(Xdmf, OneStableGridNamePerEntity) {
  Fixture fx = make_run("xdmf_names", true, 3);
  const h5::ResultXdmf v = h5::result_xdmf(File::open_read(fx.h5));
  ASSERT_EQ(v.entities.size(), 2u);
  EXPECT_EQ(v.entities[0].name, "surface");
  EXPECT_EQ(v.entities[1].name, "volume");
  ASSERT_EQ(v.entities[1].steps.size(), 3u);
  EXPECT_EQ(v.entities[1].steps[2].geometry.dataset, "/snapshots/001000/node_positions");
  EXPECT_EQ(v.entities[0].steps[1].geometry.dataset, "/snapshots/000500/surface_positions");
  EXPECT_EQ(v.entities[0].times, fx.times);
  std::ifstream in(fx.xdmf);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str().find("step_"), std::string::npos);
  EXPECT_EQ(ss.str().find("node_input_id"), std::string::npos);
}

TEST(Xdmf, RefusesIncompleteInputAndMissingFolder) {
  auto dir = cf::test::scratch_dir("xdmf_refuse");
  const fs::path h5 = dir / "partial.h5";
  {
    File f = File::create(dir / "run.h5");
    f.write("/mesh/nodes", std::vector<double>(3, 0.0), {1, 3});
    f.flush();
    fs::copy_file(cf::temp_path_for(dir / "run.h5"), h5);
  }
  EXPECT_THROW(write_sidecar(h5, dir / "partial.xdmf"), IoError);
  EXPECT_FALSE(fs::exists(dir / "partial.xdmf"));
  Fixture fx = make_run("xdmf_refuse_ok", true, 1);
  EXPECT_THROW(write_sidecar(fx.h5, dir / "no_such_folder" / "x.xdmf"), IoError);
}

TEST(Xdmf, ReferencesTheH5FileRelativeToTheXdmfFolder) {
  if (!have_python()) GTEST_SKIP() << "/usr/bin/python3 or scripts/h5check.py absent";
  Fixture fx = make_run("xdmf_relative", true, 2);
  const fs::path sub = fx.h5.parent_path() / "views";
  fs::create_directories(sub);
  const fs::path x = sub / "run.xdmf";
  write_sidecar(fx.h5, x);
  std::ifstream in(x);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find(">../run.h5:/mesh/tets<"), std::string::npos) << ss.str();
  std::string out;
  int rc = run_h5check("xdmf", x, "", &out);
  if (rc == 77) GTEST_SKIP() << out;
  EXPECT_EQ(rc, 0) << out;
}

// A real XDMF reader, when ParaView is installed (not a build dependency: skipped otherwise).
// pvbatch opens the sidecar with the Xdmf3ReaderS and prints, per time step, the name, point
// and cell count and the x-extent of each block.
TEST(Xdmf, ParaViewReadsTheTimeSeriesWhenInstalled) {
  const fs::path pvbatch = "/usr/bin/pvbatch";
  if (!fs::exists(pvbatch)) GTEST_SKIP() << "ParaView (pvbatch) not installed";
  Fixture fx = make_run("xdmf_paraview", true, 3);
  const fs::path script = fx.h5.parent_path() / "pvcheck.py";
  cf::write_file_atomically(script, [](std::ostream& os) {
    os << "import sys\n"
          "from paraview.simple import Xdmf3ReaderS\n"
          "from paraview import servermanager as sm\n"
          "r = Xdmf3ReaderS(FileName=[sys.argv[1]])\n"
          "r.UpdatePipelineInformation()\n"
          "ts = list(r.TimestepValues)\n"
          "print('steps %d' % len(ts))\n"
          "for t in ts:\n"
          "    r.UpdatePipeline(t)\n"
          "    d = sm.Fetch(r)\n"
          "    it = d.NewIterator(); it.InitTraversal(); out = []\n"
          "    while not it.IsDoneWithTraversal():\n"
          "        b = it.GetCurrentDataObject()\n"
          "        name = {5: 'surface', 10: 'volume'}.get(b.GetCellType(0), '?')\n"
          "        out.append('%s:%d/%d/%.3f' % (name, b.GetNumberOfPoints(), b.GetNumberOfCells(), "
          "b.GetBounds()[1]))\n"
          "        it.GoToNextItem()\n"
          "    print('t=%.17g %s' % (t, ' '.join(out)))\n";
  });
  const fs::path log = fx.h5.parent_path() / "pvbatch.log";
  const std::string cmd = pvbatch.string() + " '" + script.string() + "' '" + fs::absolute(fx.xdmf).string() + "' > '" +
                          log.string() + "' 2>&1";
  int status = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string out = ss.str();
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << out;
  EXPECT_NE(out.find("steps 3"), std::string::npos) << out;
  // Surface: 5 points, 6 triangles, scaled 1.0, 1.1, 1.2; volume: 5 points, 2 tets, scaled
  // 1.0, 1.05, 1.1 (it deforms); the blocks in the same order at every step (ParaView 5.11 names
  // them Block0, Block1, not by the XDMF grid names: the kind is told by the cell type).
  EXPECT_NE(out.find("t=0 surface:5/6/1.000 volume:5/2/1.000"), std::string::npos) << out;
  EXPECT_NE(out.find("t=0.011180339887498949 surface:5/6/1.100 volume:5/2/1.050"), std::string::npos) << out;
  EXPECT_NE(out.find("t=0.022360679774997897 surface:5/6/1.200 volume:5/2/1.100"), std::string::npos) << out;
}
