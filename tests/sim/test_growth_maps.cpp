// Regional growth maps (host/sim/growth_maps.hpp): readers, checks, vertex order, smoothing,
// mask, config keys, and the bitwise identity of a uniform map of 1 with a run without a map.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "host/core/error.hpp"
#include "host/gen/generate.hpp"
#include "host/io/freesurfer.hpp"
#include "host/io/surface_formats.hpp"
#include "host/mesh/normalize.hpp"
#include "host/mesh/reorder.hpp"
#include "host/sim/growth_maps.hpp"
#include "host/sim/sim_config.hpp"
#include "host/sim/simulation.hpp"
#include "testutil.hpp"

namespace cf {
namespace {

// A small normalised, reordered gmsh ellipsoid (Delaunay: the same mesh every time), and the
// surface of the mesh as read, before reordering: its vertex order is the "input" order.
struct SmallMesh {
  TetMesh mesh;      // normalised and reordered, as the runs use it
  TetSurface input;  // extract_surface of the mesh before reordering (boundary nodes in file order)
};

const SmallMesh& small_mesh() {
  static const SmallMesh m = [] {
    EllipsoidSpec spec;
    spec.a = 1.0;
    spec.b = 0.8;
    spec.c = 0.65;
    spec.h = 0.12;
    spec.algorithm3d = 1;
    SmallMesh s;
    s.mesh = generate_ellipsoid(spec);
    normalize_mesh(s.mesh);
    s.input = extract_surface(s.mesh);
    reorder_for_locality(s.mesh);
    return s;
  }();
  return m;
}

std::string write_func(const std::string& name, const std::vector<double>& v) {
  const std::string p = (test::scratch_dir("growth_maps_" + name) / (name + ".func.gii")).string();
  write_gifti_textures({SurfaceTexture{"map", v}}, p);
  return p;
}

SimConfig base_config() {
  SimConfig c;
  c.solver.growth.alpha0 = 0.5;  // growth from the first step: every multiplier acts at once
  return c;
}

std::vector<real_t> run_positions(const SimConfig& cfg, int steps) {
  Simulation sim(small_mesh().mesh, cfg);
  sim.step(steps);
  return sim.solver().x();
}

bool same_bits(const std::vector<real_t>& a, const std::vector<real_t>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(real_t)) == 0;
}

TEST(GrowthMaps, UniformMapOfOneGivesTheBitsOfARunWithoutMap) {
  const index_t S = static_cast<index_t>(small_mesh().input.surf_to_node.size());
  const std::string ones = write_func("ones", std::vector<double>(static_cast<size_t>(S), 1.0));
  const SimConfig plain = base_config();
  SimConfig mapped = plain;
  mapped.maps.alpha.path = ones;
  mapped.maps.H.path = ones;
  mapped.maps.smoothing_radius = 0.2;  // the smoothing of a constant is exactly that constant
  {
    SimSetupInfo info;
    SimConfig c = mapped;
    const SolverMesh m = build_solver_mesh(small_mesh().mesh, extract_surface(small_mesh().mesh), c, &info);
    ASSERT_EQ(m.alpha_scale.size(), static_cast<size_t>(small_mesh().mesh.num_nodes()));  // the mapped code path
    ASSERT_EQ(m.H_scale.size(), m.alpha_scale.size());
    for (real_t s : m.alpha_scale) ASSERT_EQ(s, 1.0);
  }
  const std::vector<real_t> x0 = run_positions(plain, 150);
  EXPECT_TRUE(same_bits(run_positions(mapped, 150), x0));
  // the maps act: a uniform 1.5 changes the result (so the comparison above can fail)
  SimConfig other = plain;
  other.maps.alpha.path = write_func("onefive", std::vector<double>(static_cast<size_t>(S), 1.5));
  EXPECT_FALSE(same_bits(run_positions(other, 150), x0));
}

TEST(GrowthMaps, InputOrderIsTheBoundaryInMeshFileOrder) {
  const SmallMesh& sm = small_mesh();
  // map on the input-order surface: 2 for x > 0, 1 elsewhere
  std::vector<double> v(sm.input.surf_to_node.size());
  for (size_t k = 0; k < v.size(); ++k) v[k] = sm.input.surface.V(static_cast<Eigen::Index>(k), 0) > 0 ? 2.0 : 1.0;
  SimConfig c = base_config();
  c.maps.alpha.path = write_func("half", v);
  const TetSurface surf = extract_surface(sm.mesh);
  const SolverMesh m = build_solver_mesh(sm.mesh, surf, c, nullptr);
  index_t twos = 0;
  for (size_t s = 0; s < surf.surf_to_node.size(); ++s) {
    const index_t n = surf.surf_to_node[s].v;
    ASSERT_EQ(m.alpha_scale[static_cast<size_t>(n)], surf.surface.V(static_cast<Eigen::Index>(s), 0) > 0 ? 2.0 : 1.0)
        << "surface vertex " << s;
    twos += m.alpha_scale[static_cast<size_t>(n)] == 2.0;
  }
  EXPECT_GT(twos, 0);
  // the reordering did permute the boundary, so the test tells the two orders apart
  const std::vector<index_t> idx = map_index_of_surface_vertices(sm.mesh, surf, MapVertexOrder::Input);
  index_t moved = 0;
  for (size_t s = 0; s < idx.size(); ++s) moved += idx[s] != static_cast<index_t>(s);
  EXPECT_GT(moved, 0);
  // interior nodes take the value of their closest surface vertex
  std::vector<SurfVertId> csn;
  depth_to_surface_for_nodes(sm.mesh.nodes, surf, false, &csn);
  for (index_t i = 0; i < sm.mesh.num_nodes(); ++i) {
    const index_t n = surf.surf_to_node[static_cast<size_t>(csn[static_cast<size_t>(i)].v)].v;
    ASSERT_EQ(m.alpha_scale[static_cast<size_t>(i)], m.alpha_scale[static_cast<size_t>(n)]) << "node " << i;
  }
}

TEST(GrowthMaps, ResultOrderIsTheSurfaceOrderOfTheRun) {
  const SmallMesh& sm = small_mesh();
  const TetSurface surf = extract_surface(sm.mesh);
  std::vector<double> v(surf.surf_to_node.size());
  for (size_t s = 0; s < v.size(); ++s) v[s] = 1.0 + static_cast<double>(s % 7);
  SimConfig c = base_config();
  c.maps.H.path = write_func("result_order", v);
  c.maps.order = MapVertexOrder::Result;
  const SolverMesh m = build_solver_mesh(sm.mesh, surf, c, nullptr);
  EXPECT_TRUE(m.alpha_scale.empty());  // only an H map
  for (size_t s = 0; s < v.size(); ++s) ASSERT_EQ(m.H_scale[static_cast<size_t>(surf.surf_to_node[s].v)], v[s]);
}

TEST(GrowthMaps, WrongCountNamesTheFileBothCountsAndTheConvention) {
  const index_t S = static_cast<index_t>(small_mesh().input.surf_to_node.size());
  SimConfig c = base_config();
  c.maps.alpha.path = write_func("short", std::vector<double>(static_cast<size_t>(S) - 3, 1.0));
  try {
    build_solver_mesh(small_mesh().mesh, extract_surface(small_mesh().mesh), c, nullptr);
    FAIL();
  } catch (const DataError& e) {
    const std::string m = e.what();
    EXPECT_EQ(e.kind(), "count-mismatch");
    EXPECT_NE(m.find(c.maps.alpha.path), std::string::npos) << m;
    EXPECT_NE(m.find(std::to_string(S - 3) + " values"), std::string::npos) << m;
    EXPECT_NE(m.find(std::to_string(S) + " boundary"), std::string::npos) << m;
    EXPECT_NE(m.find("map_vertex_order"), std::string::npos) << m;
  }
}

TEST(GrowthMaps, NanAndNegativeValuesAreRejectedWithTheVertex) {
  const size_t S = small_mesh().input.surf_to_node.size();
  std::vector<double> v(S, 1.0);
  v[17] = -0.5;
  const std::string neg = (test::scratch_dir("growth_maps_neg") / "lh.alpha").string();
  write_freesurfer_morph(v, neg);  // a FreeSurfer morph file
  SimConfig c = base_config();
  c.maps.alpha.path = neg;
  try {
    build_solver_mesh(small_mesh().mesh, extract_surface(small_mesh().mesh), c, nullptr);
    FAIL();
  } catch (const DataError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("vertex 17 "), std::string::npos) << m;
    EXPECT_NE(m.find("-0.5"), std::string::npos) << m;
  }
  // H multipliers must be > 0: a 0 is refused too
  v[17] = 0.0;
  c = base_config();
  c.maps.H.path = write_func("zero_h", v);
  EXPECT_THROW(build_solver_mesh(small_mesh().mesh, extract_surface(small_mesh().mesh), c, nullptr), DataError);
  // NaN in a GIFTI file (the morph writer refuses NaN; GIFTI ASCII holds it)
  const std::string nanfile = (test::scratch_dir("growth_maps_nan") / "nan.func.gii").string();
  {
    std::ofstream o(nanfile);
    o << "<?xml version=\"1.0\"?>\n<GIFTI Version=\"1.0\" NumberOfDataArrays=\"1\">\n<DataArray "
         "Intent=\"NIFTI_INTENT_NONE\" DataType=\"NIFTI_TYPE_FLOAT32\" ArrayIndexingOrder=\"RowMajorOrder\" "
         "Dimensionality=\"1\" Dim0=\""
      << S << "\" Encoding=\"ASCII\" Endian=\"LittleEndian\" ExternalFileName=\"\" ExternalFileOffset=\"\">\n<Data>";
    for (size_t k = 0; k < S; ++k) o << (k == 5 ? "NaN" : "1") << ' ';
    o << "</Data>\n</DataArray>\n</GIFTI>\n";
  }
  c = base_config();
  c.maps.alpha.path = nanfile;
  try {
    build_solver_mesh(small_mesh().mesh, extract_surface(small_mesh().mesh), c, nullptr);
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("vertex 5 "), std::string::npos) << m;
  }
}

TEST(GrowthMaps, LabelFileWithTableAndMask) {
  const SmallMesh& sm = small_mesh();
  const size_t S = sm.input.surf_to_node.size();
  // labels 3 (x > 0.3), 7 (x < -0.3), 1 elsewhere, in input order
  std::vector<double> lab(S);
  for (size_t k = 0; k < S; ++k) {
    const double x = sm.input.surface.V(static_cast<Eigen::Index>(k), 0);
    lab[k] = x > 0.3 ? 3 : x < -0.3 ? 7 : 1;
  }
  const std::string labfile = write_func("labels", lab);
  SimConfig c = base_config();
  c.maps.alpha.path = labfile;
  c.maps.alpha.labels = {{3, 2.0}, {7, 0.25}};
  try {  // label 1 is missing from the table
    build_solver_mesh(sm.mesh, extract_surface(sm.mesh), c, nullptr);
    FAIL();
  } catch (const DataError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("label 1"), std::string::npos) << m;
    EXPECT_NE(m.find("alpha_map_labels"), std::string::npos) << m;
  }
  c.maps.alpha.labels[1] = 1.0;
  // mask: a FreeSurfer ASCII label of the input-order vertices with z > 0.5
  const std::string maskfile = (test::scratch_dir("growth_maps_mask") / "lh.nogrowth.label").string();
  size_t nmask = 0;
  {
    std::vector<size_t> ids;
    for (size_t k = 0; k < S; ++k)
      if (sm.input.surface.V(static_cast<Eigen::Index>(k), 2) > 0.5) ids.push_back(k);
    std::ofstream o(maskfile);
    o << "#!ascii label  , from subject test vox2ras=TkReg\n" << ids.size() << "\n";
    for (size_t k : ids) o << k << "  0.0  0.0  0.0 0.0000000000\n";
    nmask = ids.size();
  }
  ASSERT_GT(nmask, 0u);
  c.maps.mask = maskfile;
  const TetSurface surf = extract_surface(sm.mesh);
  SimSetupInfo info;
  const SolverMesh m = build_solver_mesh(sm.mesh, surf, c, &info);
  EXPECT_EQ(info.masked_vertices, static_cast<index_t>(nmask));
  for (size_t s = 0; s < S; ++s) {
    const double x = surf.surface.V(static_cast<Eigen::Index>(s), 0),
                 z = surf.surface.V(static_cast<Eigen::Index>(s), 2);
    const double want = z > 0.5 ? 0.0 : x > 0.3 ? 2.0 : x < -0.3 ? 0.25 : 1.0;
    ASSERT_EQ(m.alpha_scale[static_cast<size_t>(surf.surf_to_node[s].v)], want) << "surface vertex " << s;
  }
  // the same mask as a per-vertex file with a threshold
  std::vector<double> zmap(S);
  for (size_t k = 0; k < S; ++k) zmap[k] = sm.input.surface.V(static_cast<Eigen::Index>(k), 2);
  c.maps.mask = write_func("zmask", zmap);
  c.maps.mask_threshold = 0.5;  // masked where z >= 0.5 (float32 file values: none equals 0.5 here)
  SimSetupInfo info2;
  build_solver_mesh(sm.mesh, surf, c, &info2);
  EXPECT_EQ(info2.masked_vertices, static_cast<index_t>(nmask));
}

TEST(GrowthMaps, SmoothingIsAGaussianAverageWithinTheRadius) {
  const SurfaceMesh& s = small_mesh().input.surface;
  const size_t S = static_cast<size_t>(s.num_vertices());
  std::vector<double> step(S);
  for (size_t k = 0; k < S; ++k) step[k] = s.V(static_cast<Eigen::Index>(k), 0) > 0 ? 2.0 : 1.0;
  EXPECT_EQ(smooth_surface_values(s.V, step, 0.0), step);
  const double r = 0.3;
  const std::vector<double> sm = smooth_surface_values(s.V, step, r);
  for (size_t k = 0; k < S; ++k) {
    ASSERT_GE(sm[k], 1.0);
    ASSERT_LE(sm[k], 2.0);
    const double x = s.V(static_cast<Eigen::Index>(k), 0);
    if (std::abs(x) > r) {
      ASSERT_EQ(sm[k], step[k]) << "vertex " << k << " is farther than r from the step";
    }
  }
  // one vertex by hand: sum w v / sum w, w = exp(-d^2 / (2 (r/2)^2)), over |d| <= r
  const Eigen::Index v0 = 0;
  double num = 0, den = 0;
  for (Eigen::Index u = 0; u < s.num_vertices(); ++u) {
    const double d2 = (s.V.row(u) - s.V.row(v0)).squaredNorm();
    if (d2 > r * r) continue;
    const double w = std::exp(-d2 / (2 * 0.25 * r * r));
    num += w * step[static_cast<size_t>(u)];
    den += w;
  }
  EXPECT_NEAR(sm[0], num / den, 1e-14);
  const std::vector<double> ones = smooth_surface_values(s.V, std::vector<double>(S, 1.0), r);
  for (double x : ones) ASSERT_EQ(x, 1.0);
}

TEST(GrowthMaps, ConfigKeysPathsAndRecording) {
  const auto dir = test::scratch_dir("growth_maps_cfg");
  const std::string cfgfile = (dir / "run.toml").string();
  {
    std::ofstream o(cfgfile);
    o << "[growth]\nalpha_map = \"maps/a.label.gii\"\nalpha_map_labels = { 1 = 2.0, 2 = 0.5 }\n"
         "map_smoothing_radius = 0.05\nno_growth_mask = \"maps/wall.label\"\nno_growth_mask_labels = [0, 5]\n"
         "map_vertex_order = \"result\"\n";
  }
  SimConfig c;
  apply_toml_config(cfgfile, c);
  const auto canon = [](const std::filesystem::path& p) { return std::filesystem::absolute(p).lexically_normal(); };
  EXPECT_EQ(c.maps.alpha.path, canon(dir / "maps" / "a.label.gii").string());
  EXPECT_EQ(c.maps.mask, canon(dir / "maps" / "wall.label").string());
  EXPECT_EQ(c.maps.alpha.labels.at(1), 2.0);
  EXPECT_EQ(c.maps.alpha.labels.at(2), 0.5);
  EXPECT_EQ(c.maps.mask_labels, (std::vector<long long>{0, 5}));
  EXPECT_EQ(c.maps.order, MapVertexOrder::Result);
  EXPECT_EQ(c.maps.smoothing_radius, 0.05);
  // round trip of the resolved config
  const std::string t = sim_config_to_toml(c);
  SimConfig d;
  apply_toml_text(t, "roundtrip", d);
  EXPECT_EQ(sim_config_to_toml(d), t);
  EXPECT_NE(sim_config_to_json(c).find("alpha_map_digest"), std::string::npos);
  // a run without maps records none of the keys
  const std::string plain = sim_config_to_toml(SimConfig{});
  for (const char* k : {"alpha_map", "H_map", "map_smoothing_radius", "map_vertex_order", "no_growth_mask"})
    EXPECT_EQ(plain.find(k), std::string::npos) << k;
  // --set
  SimConfig e;
  apply_config_assignment("growth.H_map=lh.thickness", e);
  EXPECT_TRUE(std::filesystem::path(e.maps.H.path).is_absolute());
  apply_config_assignment("growth.H_map_labels={1=2,4=0.5}", e);
  EXPECT_EQ(e.maps.H.labels.at(4), 0.5);
  // refused values
  SimConfig f;
  EXPECT_THROW(apply_toml_text("[growth]\nalpha_map_labels = { 1 = 2.0 }\n", "x.toml", f), UsageError);  // no map
  EXPECT_THROW(apply_toml_text("[growth]\nH_map = \"h.gii\"\nH_map_labels = { 1 = 0 }\n", "x.toml", f), UsageError);
  EXPECT_THROW(apply_toml_text("[growth]\nalpha_map = \"a.gii\"\nalpha_map_labels = { x = 1 }\n", "x.toml", f),
               UsageError);
  EXPECT_THROW(apply_toml_text("[growth]\nmap_smoothing_radius = -1\n", "x.toml", f), UsageError);
  EXPECT_THROW(apply_toml_text("[growth]\nmap_vertex_order = \"rcm\"\n", "x.toml", f), UsageError);
}

}  // namespace
}  // namespace cf
