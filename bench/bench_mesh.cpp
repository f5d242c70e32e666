// Mesh generation and quality throughput (Google Benchmark).
//   bench_mesh [--smoke] [benchmark flags]
// Sizes: uniform HXT ellipsoids with semi-axes 1, 0.8, 0.65 at h = 0.06 (~4e4 tets), 0.044
// (~1e5) and 0.0206 (~1e6); the graded default-study spec (h 0.028, core 0.1, fine depth
// 0.126, grade width 0.18, ~1.9e5 tets); compute_mesh_quality on the 1e5 mesh. Counters:
// tets and tets/s. --smoke runs one tiny case (h = 0.15) once, as the ctest smoke test.
// Setup (the mesh for the quality benchmark) stays outside the timed loop.
#include <benchmark/benchmark.h>

#include <cstring>
#include <string>
#include <vector>

#include "host/core/allocator.hpp"
#include "host/gen/generate.hpp"
#include "host/mesh/quality.hpp"

namespace {

cf::EllipsoidSpec brain_spec(double h) {
  cf::EllipsoidSpec s;
  s.a = 1.0;
  s.b = 0.8;
  s.c = 0.65;
  s.h = h;
  s.threads = 0;
  return s;
}

void bench_generate(benchmark::State& st, cf::EllipsoidSpec spec) {
  cf::index_t tets = 0;
  for (auto _ : st) {
    const cf::TetMesh m = cf::generate_ellipsoid(spec);
    tets = m.num_tets();
    benchmark::DoNotOptimize(m.nodes.data());
  }
  st.counters["tets"] = static_cast<double>(tets);
  st.counters["tets_per_s"] =
      benchmark::Counter(static_cast<double>(tets), benchmark::Counter::kIsIterationInvariantRate);
}

void bench_quality(benchmark::State& st, double h) {
  const cf::TetMesh m = cf::generate_ellipsoid(brain_spec(h));
  for (auto _ : st) {
    const cf::MeshQuality q = cf::compute_mesh_quality(m);
    benchmark::DoNotOptimize(q.mean_radius_ratio);
  }
  st.counters["tets"] = static_cast<double>(m.num_tets());
  st.counters["tets_per_s"] =
      benchmark::Counter(static_cast<double>(m.num_tets()), benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

int main(int argc, char** argv) {
  cf::tune_allocator_for_large_arrays();
  bool smoke = false;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--smoke") == 0)
      smoke = true;
    else
      args.push_back(argv[i]);
  }
  if (smoke) {
    benchmark::RegisterBenchmark("generate/uniform/h=0.15", bench_generate, brain_spec(0.15))
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("quality/h=0.15", bench_quality, 0.15)->Iterations(1)->Unit(benchmark::kMillisecond);
  } else {
    for (double h : {0.06, 0.044, 0.0206}) {
      benchmark::RegisterBenchmark(("generate/uniform/h=" + std::to_string(h)).c_str(), bench_generate, brain_spec(h))
          ->Iterations(1)
          ->Unit(benchmark::kSecond);
    }
    cf::EllipsoidSpec g = brain_spec(0.028);
    g.h_core = 0.1;
    g.fine_depth = 0.126;
    g.grade_width = 0.18;
    benchmark::RegisterBenchmark("generate/graded-default-study", bench_generate, g)
        ->Iterations(1)
        ->Unit(benchmark::kSecond);
    benchmark::RegisterBenchmark("quality/h=0.044", bench_quality, 0.044)->Unit(benchmark::kMillisecond);
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
