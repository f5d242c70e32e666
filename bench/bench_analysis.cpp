// Whole-surface analysis benchmark: for brain-like perturbed icospheres of ~10k, 40k, 160k
// (and with --large 640k) vertices, times each phase of analyze_surface (input checks,
// operators, textures A1+A2, fold descriptors (principal curvatures, sulcal depth, wavelength),
// heat smoothing, 10 eigenpairs, nodal domains + selection,
// spherical map + quality, convex hull) plus resampling against a second surface and the
// correlations, and prints one PERFORMANCE line per size with the peak RSS.
//   bench_analysis [--smoke] [--large] [--levels 5,6,7] [--eigenpairs 10] [--no-overlap] [--no-descriptors]
//                  [--hash]
// --no-descriptors: the analysis without the fold descriptors (as a study's comparisons run it).
// --hash adds a HASH line per size: FNV-1a of the bytes of the smoothed texture, eigenvalues,
// eigenvectors, sphere map, resampled texture, fold descriptors (shape index, curvedness,
// sulcal depth, wavelength power spectrum) and both r (a bit-identity check between builds
// or thread counts; the timings are not hashed).
// --smoke runs one tiny size (642 vertices) quickly (ctest). Reference (analysis.md): LaPy/
// scipy take 0.22 / 1.3 / 8.2 / 52 s for 10 eigenpairs at 10k / 40k / 160k / 640k.
#include <fmt/format.h>
#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "host/analysis/compare.hpp"
#include "host/analysis/icosphere.hpp"
#include "host/analysis/smoothing.hpp"
#include "host/core/allocator.hpp"

using namespace cf;
using namespace cf::analysis;

namespace {
struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) {
      h ^= c[i];
      h *= 1099511628211ull;
    }
  }
  template <class M>
  void mat(const M& m) {
    bytes(m.data(), sizeof(double) * static_cast<size_t>(m.size()));
  }
};

double peak_rss_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;  // Linux: kilobytes
}
}  // namespace

int main(int argc, char** argv) {
  cf::tune_allocator_for_large_arrays();
  std::vector<int> levels = {5, 6, 7};
  int eigenpairs = 10;
  bool overlap = true, hash = false, descriptors = true;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--no-overlap")) {
      overlap = false;
    } else if (!std::strcmp(argv[i], "--no-descriptors")) {
      descriptors = false;
    } else if (!std::strcmp(argv[i], "--hash")) {
      hash = true;
    } else if (!std::strcmp(argv[i], "--smoke")) {
      levels = {3};
    } else if (!std::strcmp(argv[i], "--large")) {
      levels = {5, 6, 7, 8};
    } else if (!std::strcmp(argv[i], "--levels") && i + 1 < argc) {
      levels.clear();
      std::stringstream ss(argv[++i]);
      std::string tok;
      while (std::getline(ss, tok, ',')) levels.push_back(std::atoi(tok.c_str()));
    } else if (!std::strcmp(argv[i], "--eigenpairs") && i + 1 < argc) {
      eigenpairs = std::atoi(argv[++i]);
    } else {
      fmt::print(stderr,
                 "usage: {} [--smoke] [--large] [--levels 5,6,7] [--eigenpairs 10] [--no-overlap] [--no-descriptors] "
                 "[--hash]\n",
                 argv[0]);
      return 2;
    }
  }
  fmt::print("bench_analysis: {} OpenMP threads, {} eigenpairs, texture A2, consistent mass\n", omp_get_max_threads(),
             eigenpairs);
  fmt::print("{:>8} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>8} {:>8}\n", "vertices", "check",
             "ops", "tex", "desc", "smooth", "eigen", "select", "map", "hull", "resamp", "total_s", "peakMB");
  for (int level : levels) {
    const SurfaceMesh A = make_brainlike_surface(level, 0.04, 9.0);
    const SurfaceMesh B = make_brainlike_surface(level, 0.05, 9.0);  // the "second surface"
    CompareOptions opt;
    opt.eigen.num_pairs = eigenpairs;
    opt.overlap_chains = overlap;
    opt.descriptors = descriptors;
    const double T = default_smoothing_time(4.0 * 3.14159);
    SurfaceAnalysis b = analyze_surface(B, opt, T);  // untimed: the other side
    // Only B's map, texture and vertex areas are needed for the resampling: drop its
    // eigenvectors so the peak RSS measures one surface's analysis plus B's map.
    b.eig.vectors.resize(0, 0);
    b.selection.aligned.resize(0, 0);
    const auto t0 = std::chrono::steady_clock::now();
    const SurfaceAnalysis a = analyze_surface(A, opt, T);
    const auto t1 = std::chrono::steady_clock::now();
    if (a.status != "OK" || b.status != "OK") {
      fmt::print(stderr, "analysis status {} / {} at level {}\n", a.status, b.status, level);
      return 1;
    }
    ResampleStats st;
    const Eigen::VectorXd a_on_b = resample_on_sphere(a.sphere, A.F, a.texture, b.sphere, &st);
    const Correlation r = pearson(a_on_b, b.texture), rw = pearson_weighted(a_on_b, b.texture, b.vertex_area);
    const auto t2 = std::chrono::steady_clock::now();
    const double ta = std::chrono::duration<double>(t1 - t0).count();
    const double tr = std::chrono::duration<double>(t2 - t1).count();
    const PhaseTimes& p = a.times;
    fmt::print(
        "{:>8} {:>7.3f} {:>7.3f} {:>7.3f} {:>7.3f} {:>7.3f} {:>7.3f} {:>7.3f} {:>7.3f} {:>7.3f} {:>7.3f} {:>8.3f} "
        "{:>8.1f}\n",
        A.num_vertices(), p.check, p.operators, p.textures, p.descriptors, p.smoothing, p.eigen, p.selection, p.map,
        p.shape, tr, ta + tr, peak_rss_mb());
    fmt::print(
        "PERFORMANCE vertices={} total_s={:.3f} eigen_s={:.3f} eigen_backend={} arpack_restarts={} "
        "solves={} residual={:.1e} r={:.5f} r_area={:.5f} fallbacks={} peak_rss_mb={:.1f}\n",
        A.num_vertices(), ta + tr, p.eigen, a.eig.backend, a.eig.iterations, a.eig.operator_applications,
        a.eig.max_residual, r.r, rw.r, st.fallbacks(), peak_rss_mb());
    if (hash) {
      Fnv f;
      f.mat(a.texture);
      f.mat(a.eig.values);
      f.mat(a.eig.vectors);
      f.mat(a.sphere);
      f.mat(a_on_b);
      f.mat(a.shape_index);
      f.mat(a.curvedness);
      f.mat(a.sulcal_depth);
      f.mat(a.wavelength.power);
      f.bytes(&r.r, sizeof r.r);
      f.bytes(&rw.r, sizeof rw.r);
      fmt::print("HASH vertices={} threads={} analysis_fnv1a={:016x} r={:.17g} r_area={:.17g} lambda_9={:.17g}\n",
                 A.num_vertices(), omp_get_max_threads(), f.h, r.r, rw.r, a.eig.values[a.eig.values.size() - 1]);
    }
  }
  return 0;
}
