// The memory estimate of a run (host/sim/run.hpp): its parts match the sizes of the containers
// a run holds, the limit is parsed and resolved as documented, and a run over the limit is
// refused with a DataError before the solver state is allocated.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <malloc.h>
#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "host/core/error.hpp"
#include "host/gen/generate.hpp"
#include "host/mesh/normalize.hpp"
#include "host/mesh/reorder.hpp"
#include "host/sim/run.hpp"
#include "host/sim/simulation.hpp"
#include "sim/cube_mesh.hpp"
#include "testutil.hpp"

namespace cf {
namespace {

template <class C>
size64_t bytes_of(const C& c) {
  return static_cast<size64_t>(c.size() * sizeof(c.data()[0]));
}
size64_t tet_mesh_bytes(const TetMesh& m) {
  return bytes_of(m.nodes) + bytes_of(m.tets) + bytes_of(m.tet_domain) + bytes_of(m.file_triangles) +
         bytes_of(m.node_input_id) + bytes_of(m.tet_input_id);
}
size64_t tet_surface_bytes(const TetSurface& s) {
  return bytes_of(s.surface.V) + bytes_of(s.surface.F) + bytes_of(s.surf_to_node) + bytes_of(s.node_to_surf) +
         bytes_of(s.face_tet) + bytes_of(s.vertex_normals);
}

TEST(RunMemory, EstimateMatchesTheContainersOfARun) {
  EllipsoidSpec spec;
  spec.a = 1.0;
  spec.b = 0.8;
  spec.c = 0.65;
  spec.h = 0.12;
  spec.algorithm3d = 1;
  TetMesh mesh = generate_ellipsoid(spec);
  normalize_mesh(mesh);
  reorder_for_locality(mesh);
  const TetSurface surf = extract_surface(mesh);
  SimConfig cfg;
  SimConfig resolved = cfg;
  SimSetupInfo info;
  const SolverMesh sm = build_solver_mesh(mesh, surf, resolved, &info);
  const Simulation sim(mesh, surf, cfg);
  const index_t N = mesh.num_nodes(), T = mesh.num_tets(), S = surf.surface.num_vertices(),
                F = surf.surface.num_faces();
  const std::size_t snaps = 4;
  const RunMemoryEstimate est = estimate_run_memory(N, T, S, F, snaps, false);

  EXPECT_EQ(est.solver, estimate_solver_bytes(N, T, S));
  EXPECT_NEAR(static_cast<double>(est.solver) / static_cast<double>(sim.solver().state_bytes()), 1.0, 0.2);
  // The host part counts what run_simulation holds: three meshes, two surfaces, the depth, the
  // SolverMesh during the solver's construction, and the largest output buffer. The estimate
  // takes the file triangles as F (a generated mesh has none): an upper bound within 15 %.
  const size64_t solver_mesh = bytes_of(sm.x0) + bytes_of(sm.tets) + bytes_of(sm.depth) + bytes_of(sm.gr) +
                               bytes_of(sm.node_normal) + bytes_of(sm.surf_to_node) + bytes_of(sm.surf_faces);
  const size64_t host = 3 * tet_mesh_bytes(mesh) + 2 * tet_surface_bytes(surf) + bytes_of(sim.depth()) + solver_mesh +
                        std::max<size64_t>(24 * N, 16 * T);
  EXPECT_GE(est.host, host);
  EXPECT_LE(static_cast<double>(est.host), 1.15 * static_cast<double>(host));
  // Snapshots: the surface positions of each (and the node positions with snapshot_nodes).
  const MatX3r sp = sim.surface_positions();
  EXPECT_EQ(est.snapshots, static_cast<size64_t>(snaps) * bytes_of(sp));
  EXPECT_EQ(estimate_run_memory(N, T, S, F, snaps, true).snapshots,
            static_cast<size64_t>(snaps) * (bytes_of(sp) + bytes_of(sim.node_positions())));
  EXPECT_EQ(est.total(), est.solver + est.host + est.snapshots);
}

TEST(RunMemory, LimitIsParsedWithBinarySuffixes) {
  EXPECT_EQ(parse_memory_limit("4096", "x").bytes, 4096);
  EXPECT_EQ(parse_memory_limit("512M", "x").bytes, size64_t{512} << 20);
  EXPECT_EQ(parse_memory_limit("512MB", "x").bytes, size64_t{512} << 20);
  EXPECT_EQ(parse_memory_limit("1.5G", "x").bytes, size64_t{3} << 29);
  EXPECT_EQ(parse_memory_limit("2k", "x").bytes, 2048);
  EXPECT_EQ(parse_memory_limit("1T", "x").bytes, size64_t{1} << 40);
  EXPECT_TRUE(parse_memory_limit("8G", "x").enforce);
  EXPECT_FALSE(parse_memory_limit("off", "x").enforce);
  for (const char* bad : {"", "lots", "-1G", "0", "12Q", "nan", "inf", "1e30G", "5 G"}) {
    try {
      parse_memory_limit(bad, "--memory-limit");
      ADD_FAILURE() << "'" << bad << "' accepted";
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("--memory-limit '") + bad + "'"), std::string::npos) << e.what();
    }
  }
}

TEST(RunMemory, MemAvailableIsReadFromMeminfo) {
  const auto dir = test::scratch_dir("run_memory_meminfo");
  {
    std::ofstream f(dir / "meminfo");
    f << "MemTotal:       16384000 kB\nMemFree:         1000000 kB\nMemAvailable:    7654321 kB\nBuffers: 1 kB\n";
  }
  EXPECT_EQ(read_mem_available((dir / "meminfo").string()), size64_t{7654321} * 1024);
  {
    std::ofstream f(dir / "old");
    f << "MemTotal:       16384000 kB\nMemFree:         1000000 kB\n";  // kernels before 3.14
  }
  EXPECT_EQ(read_mem_available((dir / "old").string()), 0);
  EXPECT_EQ(read_mem_available((dir / "absent").string()), 0);
  if (std::filesystem::exists("/proc/meminfo")) {
    EXPECT_GT(read_mem_available(), 0);
  }
}

TEST(RunMemory, OptionThenEnvironmentThenAvailableMemory) {
  ::setenv("CORTEXFOLD_MEMORY_LIMIT", "3M", 1);
  MemoryLimit l = resolve_memory_limit("");
  EXPECT_EQ(l.bytes, size64_t{3} << 20);
  EXPECT_EQ(l.source, "CORTEXFOLD_MEMORY_LIMIT");
  l = resolve_memory_limit("1G");
  EXPECT_EQ(l.bytes, size64_t{1} << 30);
  EXPECT_EQ(l.source, "--memory-limit");
  EXPECT_FALSE(resolve_memory_limit("off").enforce);
  ::setenv("CORTEXFOLD_MEMORY_LIMIT", "nonsense", 1);
  EXPECT_THROW(resolve_memory_limit(""), UsageError);
  ::unsetenv("CORTEXFOLD_MEMORY_LIMIT");
  if (std::filesystem::exists("/proc/meminfo")) {
    l = resolve_memory_limit("");
    EXPECT_TRUE(l.enforce);
    EXPECT_GT(l.bytes, 0);
    EXPECT_LE(l.bytes, read_mem_available());  // the cgroup's room can only lower it
  }
}

TEST(RunMemory, CheckNamesTheRunTheEstimateAndTheOverride) {
  RunMemoryEstimate e;
  e.solver = size64_t{3} << 30;
  e.host = size64_t{1} << 30;
  e.snapshots = size64_t{512} << 20;
  MemoryLimit lim = parse_memory_limit("4G", "--memory-limit");
  try {
    check_run_memory(e, lim, "brain.mesh");
    FAIL() << "4.5 GiB passed a 4 GiB limit";
  } catch (const DataError& err) {
    const std::string m = err.what();
    EXPECT_EQ(err.kind(), "memory");
    EXPECT_EQ(err.exit_code(), 1);
    for (const char* part : {"brain.mesh", "needs about 4.50 GiB", "solver 3.00 GiB", "--memory-limit allows 4.00 GiB",
                             "--memory-limit SIZE|off"})
      EXPECT_NE(m.find(part), std::string::npos) << part << " not in: " << m;
  }
  EXPECT_NO_THROW(check_run_memory(e, parse_memory_limit("4608M", "x"), "brain.mesh"));  // exactly the estimate
  EXPECT_NO_THROW(check_run_memory(e, parse_memory_limit("off", "x"), "brain.mesh"));
  EXPECT_EQ(format_bytes(999), "999 B");
  EXPECT_EQ(format_bytes(1536), "1.5 KiB");
  EXPECT_EQ(format_bytes(size64_t{5} << 20), "5.0 MiB");
  EXPECT_NE(describe_run_memory(e, 4, lim).find("estimated memory 4.50 GiB"), std::string::npos);
}

// The refusal comes before the solver is built: under an address-space limit that leaves room
// for the mesh and its surface but not for the solver, a run over its memory limit ends with the
// DataError, not std::bad_alloc, and writes nothing.
TEST(RunMemory, RunOverTheLimitIsRefusedBeforeAllocating) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  // The sanitizers' allocators reserve shadow memory and quarantine freed blocks: an
  // address-space limit measures them, not the run.
  GTEST_SKIP() << "address-space limits are meaningless under ASan/TSan";
#endif
  const auto dir = test::scratch_dir("run_memory_refused");
  RunSpec spec;
  spec.mesh = test::kuhn_cube(50);  // 750 000 tets, 132 651 nodes: ~240 MB for a run
  spec.steps = 10;
  spec.out = dir / "run.h5";
  spec.quiet = true;
  const TetSurface s = extract_surface(spec.mesh);
  const RunMemoryEstimate est = estimate_run_memory(spec.mesh.num_nodes(), spec.mesh.num_tets(),
                                                    s.surface.num_vertices(), s.surface.num_faces(), 2, false);
  ASSERT_GT(est.total(), size64_t{200} << 20);
  spec.memory_limit = fmt::format("{}", est.total() / 2);

  // Headroom: the perturbed mesh copy and extract_surface's face list (28 bytes per tet face)
  // fit; the rest of the run (another mesh copy, the SolverMesh, the solver) does not.
  const size64_t before_check =
      2 * (28 * spec.mesh.num_nodes() + 24 * spec.mesh.num_tets()) + 112 * spec.mesh.num_tets();
  const size64_t headroom = before_check + (size64_t{40} << 20);
  ASSERT_LT(headroom, est.total() - (28 * spec.mesh.num_nodes() + 24 * spec.mesh.num_tets()));
  mallopt(M_ARENA_MAX, 1);  // no per-thread malloc arenas (64 MB address-space reservations each)
#pragma omp parallel
  { (void)omp_get_thread_num(); }  // OpenMP threads (and their stacks) exist before the limit
  std::ifstream st("/proc/self/status");
  std::string line;
  long long vm_kb = -1;
  while (std::getline(st, line))
    if (line.rfind("VmSize:", 0) == 0) vm_kb = std::stoll(line.substr(7));
  ASSERT_GT(vm_kb, 0);
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_AS, &old), 0);
  rlimit lim = old;
  lim.rlim_cur = static_cast<rlim_t>(vm_kb * 1024 + headroom);
  ASSERT_EQ(setrlimit(RLIMIT_AS, &lim), 0);
  std::string what;
  bool refused = false, bad_alloc = false;
  try {
    run_simulation(spec);
  } catch (const DataError& e) {
    refused = e.kind() == "memory";
    what = e.what();
  } catch (const std::bad_alloc&) {
    bad_alloc = true;
  }
  setrlimit(RLIMIT_AS, &old);
  EXPECT_TRUE(refused) << (bad_alloc ? "std::bad_alloc: the run allocated before checking" : what);
  EXPECT_NE(what.find("kuhn_cube(50)"), std::string::npos) << what;
  EXPECT_FALSE(std::filesystem::exists(spec.out));
  EXPECT_FALSE(std::filesystem::exists(default_checkpoint_path(spec.out)));
  // Without the memory limit (and the address-space limit) the same spec would be allowed:
  // the refusal was the limit's.
  spec.memory_limit = fmt::format("{}", est.total());
  EXPECT_NO_THROW(check_run_memory(est, resolve_memory_limit(spec.memory_limit), "x"));
}

}  // namespace
}  // namespace cf
