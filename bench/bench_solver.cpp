// Benchmark of the explicit growth solver: full steps (element volumes, nodal J, element
// forces, contact, node update) on ellipsoid meshes, for every scatter variant at 1 and 2
// threads. Plain binary (not Google Benchmark: one configuration takes seconds, and the
// figures wanted are rates per thread and per CPU-second, printed as greppable lines).
//
//   bench_solver [--smoke] [--sizes 1e5,1e6] [--threads 1,2] [--variants block,element,atomic,thread-buffers]
//                [--seconds S] [--grid] [--isa avx512|avx2|baseline[,...]] [--min-tets-per-thread N]
//                [--block-size B] [--rounds R] [--interleave-sizes] [--reorder rcm|hilbert]
//
// --isa takes a list; with --rounds every round runs each ISA (one Simulation each) and the
// ISA_RATIO lines give the per-round rate of each ISA over the first listed one, e.g.
// `--isa baseline,avx2 --rounds 8` prints avx2/baseline. An ISA the CPU lacks falls back
// (isa= in the output names the kernels that ran).
//
// Mesh (default): cf::generate_ellipsoid (gmsh HXT, uniform h) with semi-axes (1, 0.8, 0.7),
// h chosen so that the tet count is within ~5 % of the requested one (the regular-tet
// estimate with edge 1.28 h, measured on HXT meshes of 3e4-2e5 tets), normalised and
// RCM-reordered like a real input. --grid: a structured grid of cubes (6 tets each, Kuhn split)
// clipped to the same ellipsoid (cubes whose centre is inside); meshes instantly.
// --interleave-sizes (with --rounds R; first --variants entry, first --isa): every size's
// Simulation is built first (all alive at once: check free memory for 1e7 tets), then each
// round runs every size x thread count for --seconds, so sizes are compared under the same
// load; SIZE_RATIO lines give the per-round per-thread rate of each size over the first size,
// MEMORY lines the solver state (state_bytes) and the peak RSS per tet.
// --reorder: node/tet ordering applied after normalisation (host/mesh/reorder.hpp; rcm default).
// Output, one line per run:
//   PERFORMANCE tets=... variant=... threads=... isa=... colours=... steps=... tet_steps_per_s=...
//     per_thread=... per_cpu_s=... bytes_per_tet=... volumes=..% nodal=..% forces=..% contact=..% update=..%
//     rebuild=..%
#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "host/core/allocator.hpp"
#include "host/core/error.hpp"
#include "host/gen/generate.hpp"
#include "host/mesh/normalize.hpp"
#include "host/mesh/reorder.hpp"
#include "host/sim/simulation.hpp"

namespace {

using Phase = cf::StepPhase;

double cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

cf::TetMesh clipped_grid_ellipsoid(double target_tets) {
  const double ax = 1.0, ay = 0.8, az = 0.7;
  // tets ~ 6 * (pi/6) * (2ax 2ay 2az) / h^3
  const double h = std::cbrt(6 * (M_PI / 6) * 8 * ax * ay * az / target_tets);
  const int nx = static_cast<int>(std::ceil(2 * ax / h)), ny = static_cast<int>(std::ceil(2 * ay / h)),
            nz = static_cast<int>(std::ceil(2 * az / h));
  auto id = [&](int i, int j, int k) { return static_cast<cf::index_t>((k * (ny + 1) + j) * (nx + 1) + i); };
  std::vector<cf::index_t> used(static_cast<size_t>((nx + 1) * (ny + 1) * (nz + 1)), -1);
  std::vector<cf::index_t> tets;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double cx = -ax + (i + 0.5) * h, cy = -ay + (j + 0.5) * h, cz = -az + (k + 0.5) * h;
        if ((cx * cx) / (ax * ax) + (cy * cy) / (ay * ay) + (cz * cz) / (az * az) > 1) continue;
        for (const auto& p : perms) {
          int c[3] = {0, 0, 0};
          tets.push_back(id(i, j, k));
          for (int s = 0; s < 3; ++s) {
            c[p[s]] = 1;
            tets.push_back(id(i + c[0], j + c[1], k + c[2]));
          }
        }
      }
  cf::TetMesh m;
  std::vector<Eigen::RowVector3d> pts;
  for (auto& t : tets) {
    if (used[static_cast<size_t>(t)] < 0) {
      const int i = t % (nx + 1), j = (t / (nx + 1)) % (ny + 1), k = t / ((nx + 1) * (ny + 1));
      used[static_cast<size_t>(t)] = static_cast<cf::index_t>(pts.size());
      pts.emplace_back(-ax + i * h, -ay + j * h, -az + k * h);
    }
    t = used[static_cast<size_t>(t)];
  }
  m.nodes.resize(static_cast<Eigen::Index>(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) m.nodes.row(static_cast<Eigen::Index>(i)) = pts[i];
  m.tets.resize(static_cast<Eigen::Index>(tets.size() / 4), 4);
  for (size_t e = 0; e < tets.size() / 4; ++e)
    for (int a = 0; a < 4; ++a) m.tets(static_cast<Eigen::Index>(e), a) = tets[4 * e + static_cast<size_t>(a)];
  m.tet_domain.assign(tets.size() / 4, 1);
  m.reset_input_ids();
  m.source = "clipped grid ellipsoid";
  cf::validate_tet_mesh(m);
  return m;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

/// Steps `s`, `chunk` steps at a time, until `seconds` of wall time have passed; returns the
/// steps taken and the wall time in *wall.
int step_for_seconds(cf::GrowthSolver& s, double seconds, int chunk, double* wall) {
  int steps = 0;
  const auto w0 = std::chrono::steady_clock::now();
  do {
    steps += s.step(chunk);
    *wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  } while (*wall < seconds);
  return steps;
}

}  // namespace

/// --rounds R: one Simulation per ISA, R rounds; each round runs every ISA x thread count for
/// `seconds` of wall time, one after the other. On a shared machine the load drifts between runs
/// of seconds; rates measured alternately inside one round see the same load, so the per-round
/// ratio (median over rounds) is the robust figure for both the thread speed-up and the ISA
/// speed-up; best = the least disturbed round.
void interleaved_rounds(const cf::TetMesh& mesh, const cf::TetSurface& surf, const cf::SimConfig& cfg0,
                        const std::vector<std::string>& isas, const std::string& vname, const std::vector<int>& threads,
                        int rounds, double seconds) {
  const double T = mesh.num_tets();
  omp_set_num_threads(*std::max_element(threads.begin(), threads.end()));
  std::vector<std::unique_ptr<cf::Simulation>> sims;
  for (const auto& isa : isas) {
    cf::SimConfig cfg = cfg0;
    cfg.solver.allow_avx512 = isa == "avx512";
    cfg.solver.allow_avx2 = isa != "baseline";
    sims.push_back(std::make_unique<cf::Simulation>(mesh, surf, cfg));
    sims.back()->solver().step(3);
  }
  const size_t ni = isas.size(), nt = threads.size();
  // rate[i][t]: rates of ISA i at thread count t, one per round
  std::vector<std::vector<std::vector<double>>> rate(ni, std::vector<std::vector<double>>(nt));
  std::vector<std::vector<std::vector<double>>> ratio = rate, isa_ratio = rate;
  for (int r = 0; r < rounds; ++r) {
    std::vector<std::vector<double>> this_round(ni, std::vector<double>(nt));
    for (size_t t = 0; t < nt; ++t)
      for (size_t i = 0; i < ni; ++i) {
        auto& s = sims[i]->solver();
        omp_set_num_threads(threads[t]);
        s.step(1);
        s.reset_phase_times();
        double wall = 0;
        const int steps = step_for_seconds(s, seconds, 2, &wall);
        this_round[i][t] = T * steps / wall;
        rate[i][t].push_back(this_round[i][t]);
        const auto& pt = s.phase_times();
        std::printf(
            "ROUND %d tets=%d variant=%s isa=%s threads=%d tet_steps_per_s=%.4g volumes_ns=%.2f forces_ns=%.2f "
            "contact_ns=%.2f update_ns=%.2f\n",
            r, mesh.num_tets(), vname.c_str(), s.kernel_isa(), threads[t], this_round[i][t],
            1e9 * pt[Phase::Volumes] / (T * steps), 1e9 * pt[Phase::Forces] / (T * steps),
            1e9 * pt[Phase::Contact] / (T * steps), 1e9 * (pt[Phase::Update] + pt[Phase::NodalJ]) / (T * steps));
      }
    for (size_t i = 0; i < ni; ++i)
      for (size_t t = 0; t < nt; ++t) {
        ratio[i][t].push_back(this_round[i][t] / this_round[i][0]);
        isa_ratio[i][t].push_back(this_round[i][t] / this_round[0][t]);
      }
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  auto best = [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); };
  auto worst = [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); };
  for (size_t i = 0; i < ni; ++i) {
    const char* name = sims[i]->solver().kernel_isa();
    for (size_t t = 0; t < nt; ++t)
      std::printf(
          "SCALING tets=%d variant=%s isa=%s threads=%d rounds=%d best=%.4g median=%.4g best_per_thread=%.4g "
          "speedup_of_best=%.3f median_round_speedup=%.3f (vs threads=%d)\n",
          mesh.num_tets(), vname.c_str(), name, threads[t], rounds, best(rate[i][t]), median(rate[i][t]),
          best(rate[i][t]) / threads[t], best(rate[i][t]) / best(rate[i][0]), median(ratio[i][t]), threads[0]);
    if (i == 0) continue;
    // the ISA speed-up: rate of this ISA over the first listed one, per round (same load)
    for (size_t t = 0; t < nt; ++t)
      std::printf(
          "ISA_RATIO tets=%d variant=%s isa=%s vs=%s threads=%d rounds=%d median_round_ratio=%.3f min=%.3f max=%.3f "
          "ratio_of_best=%.3f\n",
          mesh.num_tets(), vname.c_str(), name, sims[0]->solver().kernel_isa(), threads[t], rounds,
          median(isa_ratio[i][t]), worst(isa_ratio[i][t]), best(isa_ratio[i][t]), best(rate[i][t]) / best(rate[0][t]));
  }
  std::fflush(stdout);
}

struct SizedSim {
  std::unique_ptr<cf::Simulation> sim;
  double tets = 0;
  std::string reorder;
};

double peak_rss_bytes() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return 1024.0 * static_cast<double>(ru.ru_maxrss);  // Linux: kilobytes
}

/// --interleave-sizes: rounds over sizes x threads (same load for every size inside a round).
void interleaved_sizes(std::vector<SizedSim>& sims, const std::vector<int>& threads, int rounds, double seconds) {
  const size_t ns = sims.size(), nt = threads.size();
  // per_thread[s][t]: per-thread rate of size s at thread count t, one per round
  std::vector<std::vector<std::vector<double>>> per_thread(ns, std::vector<std::vector<double>>(nt));
  std::vector<std::vector<std::vector<double>>> ratio = per_thread;
  for (int r = 0; r < rounds; ++r) {
    std::vector<std::vector<double>> this_round(ns, std::vector<double>(nt));
    for (size_t t = 0; t < nt; ++t)
      for (size_t i = 0; i < ns; ++i) {
        auto& s = sims[i].sim->solver();
        omp_set_num_threads(threads[t]);
        s.step(1);
        s.reset_phase_times();
        double wall = 0;
        const int steps = step_for_seconds(s, seconds, 1, &wall);
        const double T = sims[i].tets;
        this_round[i][t] = T * steps / wall / threads[t];
        per_thread[i][t].push_back(this_round[i][t]);
        const auto& pt = s.phase_times();
        std::printf(
            "ROUND %d tets=%.0f reorder=%s isa=%s threads=%d steps=%d per_thread=%.4g volumes_ns=%.2f "
            "forces_ns=%.2f contact_ns=%.2f update_ns=%.2f\n",
            r, T, sims[i].reorder.c_str(), s.kernel_isa(), threads[t], steps, this_round[i][t],
            1e9 * pt[Phase::Volumes] / (T * steps), 1e9 * pt[Phase::Forces] / (T * steps),
            1e9 * pt[Phase::Contact] / (T * steps), 1e9 * (pt[Phase::Update] + pt[Phase::NodalJ]) / (T * steps));
        std::fflush(stdout);
      }
    for (size_t i = 0; i < ns; ++i)
      for (size_t t = 0; t < nt; ++t) ratio[i][t].push_back(this_round[i][t] / this_round[0][t]);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  for (size_t i = 0; i < ns; ++i)
    for (size_t t = 0; t < nt; ++t) {
      const auto& q = ratio[i][t];
      std::printf(
          "SIZE_RATIO tets=%.0f reorder=%s vs_tets=%.0f vs_reorder=%s threads=%d rounds=%d per_thread_median=%.4g "
          "median_round_ratio=%.3f min=%.3f max=%.3f\n",
          sims[i].tets, sims[i].reorder.c_str(), sims[0].tets, sims[0].reorder.c_str(), threads[t], rounds,
          median(per_thread[i][t]), median(q), *std::min_element(q.begin(), q.end()),
          *std::max_element(q.begin(), q.end()));
    }
  // Orderings of the same mesh against its first listed ordering, per round.
  for (size_t i = 1; i < ns; ++i) {
    if (sims[i].tets != sims[i - 1].tets) continue;
    size_t j = i;
    while (j > 0 && sims[j - 1].tets == sims[i].tets) --j;
    for (size_t t = 0; t < nt; ++t) {
      std::vector<double> q;
      for (int r = 0; r < rounds; ++r) q.push_back(per_thread[i][t][r] / per_thread[j][t][r]);
      std::printf(
          "ORDER_RATIO tets=%.0f reorder=%s vs=%s threads=%d rounds=%d median_round_ratio=%.3f min=%.3f "
          "max=%.3f\n",
          sims[i].tets, sims[i].reorder.c_str(), sims[j].reorder.c_str(), threads[t], rounds, median(q),
          *std::min_element(q.begin(), q.end()), *std::max_element(q.begin(), q.end()));
    }
  }
  std::fflush(stdout);
}

int main(int argc, char** argv) {
  cf::tune_allocator_for_large_arrays();
  bool smoke = false, use_gmsh = true;
  std::vector<std::string> isas = {"avx512"};
  long min_tets_per_thread = 0;
  long block_size = 0;  // 0: the solver default
  std::vector<double> sizes = {1e5, 1e6};
  std::vector<int> threads = {1, 2};
  std::vector<std::string> variants = {"block", "element", "atomic", "thread-buffers"};
  double seconds = 2.0;
  int rounds = 0;  // > 0: interleaved rounds (see --rounds)
  bool interleave_sizes = false;
  std::vector<std::string> reorders = {"rcm"};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_solver: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--smoke")
      smoke = true;
    else if (a == "--grid")
      use_gmsh = false;
    else if (a == "--gmsh")
      use_gmsh = true;
    else if (a == "--isa")
      isas = split(next());
    else if (a == "--baseline-isa")
      isas = {"baseline"};
    else if (a == "--min-tets-per-thread")
      min_tets_per_thread = std::stol(next());
    else if (a == "--block-size")
      block_size = std::stol(next());
    else if (a == "--seconds")
      seconds = std::stod(next());
    else if (a == "--rounds")
      rounds = std::stoi(next());
    else if (a == "--interleave-sizes")
      interleave_sizes = true;
    else if (a == "--reorder")
      reorders = split(next());
    else if (a == "--sizes") {
      sizes.clear();
      for (auto& s : split(next())) sizes.push_back(std::stod(s));
    } else if (a == "--threads") {
      threads.clear();
      for (auto& s : split(next())) threads.push_back(std::stoi(s));
    } else if (a == "--variants")
      variants = split(next());
    else {
      std::fprintf(stderr, "bench_solver: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  for (const auto& isa : isas)
    if (isa != "avx512" && isa != "avx2" && isa != "baseline") {
      std::fprintf(stderr, "bench_solver: unknown --isa %s (give avx512, avx2 or baseline, comma-separated)\n",
                   isa.c_str());
      return 2;
    }
  std::vector<cf::NodeOrdering> orderings;
  for (const auto& name : reorders) {
    orderings.emplace_back();
    if (!cf::parse_node_ordering(name, &orderings.back())) {
      std::fprintf(stderr, "bench_solver: unknown --reorder %s (give rcm or hilbert, comma-separated)\n", name.c_str());
      return 2;
    }
  }
  if (orderings.size() > 1 && !interleave_sizes) {
    std::fprintf(stderr, "bench_solver: several --reorder orderings need --interleave-sizes\n");
    return 2;
  }
  if (interleave_sizes && rounds < 1) {
    std::fprintf(stderr, "bench_solver: --interleave-sizes needs --rounds R (R >= 1)\n");
    return 2;
  }
  if (smoke) {
    sizes = {3e3};
    seconds = 0.05;
  }
  try {
    std::vector<SizedSim> sized;
    for (double target : sizes) {
      cf::TetMesh mesh;
      if (use_gmsh) {
        cf::EllipsoidSpec spec;
        spec.a = 1.0;
        spec.b = 0.8;
        spec.c = 0.7;
        // regular-tet volume (1.28 h)^3 / (6 sqrt 2): measured so that the tet count is within ~5 %
        spec.h = std::cbrt(6 * std::sqrt(2.0) * (4.0 / 3.0 * M_PI * 0.56) / target) / 1.28;
        mesh = cf::generate_ellipsoid(spec);
      } else {
        mesh = clipped_grid_ellipsoid(target);
      }
      cf::normalize_mesh(mesh);
      const cf::TetMesh generated = orderings.size() > 1 ? mesh : cf::TetMesh{};
      for (size_t oi = 0; oi < orderings.size(); ++oi) {
        if (oi > 0) mesh = generated;
        cf::reorder_for_locality(mesh, orderings[oi]);
        const std::string& reorder = reorders[oi];
        const cf::TetSurface surf = cf::extract_surface(mesh);
        const double T = mesh.num_tets();
        std::printf("# mesh: %s, %d nodes, %d tets, %d surface vertices\n", mesh.source.c_str(), mesh.num_nodes(),
                    mesh.num_tets(), surf.surface.num_vertices());
        for (const auto& vname : variants) {
          if (interleave_sizes && vname != variants.front()) continue;
          cf::SimConfig cfg;
          if (!cf::parse_scatter_variant(vname, &cfg.solver.scatter)) {
            std::fprintf(stderr, "bench_solver: unknown variant %s\n", vname.c_str());
            return 2;
          }
          cfg.solver.min_tets_per_thread = static_cast<cf::index_t>(min_tets_per_thread);
          if (block_size > 0) cfg.solver.block_size = static_cast<cf::index_t>(block_size);
          // mesh spacing of the normalised mesh: mean surface edge length
          double el = 0;
          const auto& F = surf.surface.F;
          for (Eigen::Index f = 0; f < F.rows(); ++f)
            el += (surf.surface.V.row(F(f, 0)) - surf.surface.V.row(F(f, 1))).norm();
          cfg.solver.a = el / static_cast<double>(F.rows());
          cfg.solver.growth.H0 = std::max(0.042, 2.5 * cfg.solver.a);
          if (interleave_sizes) {
            cfg.solver.allow_avx512 = isas.front() == "avx512";
            cfg.solver.allow_avx2 = isas.front() != "baseline";
            omp_set_num_threads(*std::max_element(threads.begin(), threads.end()));
            const double rss0 = peak_rss_bytes();
            SizedSim z;
            z.tets = T;
            z.reorder = reorder;
            z.sim = std::make_unique<cf::Simulation>(mesh, surf, cfg);
            z.sim->solver().step(3);
            std::printf(
                "MEMORY tets=%.0f nodes=%d reorder=%s state_bytes_per_tet=%.1f peak_rss_growth_per_tet=%.1f "
                "peak_rss_mb=%.1f\n",
                T, mesh.num_nodes(), reorder.c_str(), static_cast<double>(z.sim->solver().state_bytes()) / T,
                (peak_rss_bytes() - rss0) / T, peak_rss_bytes() / 1048576.0);
            std::fflush(stdout);
            sized.push_back(std::move(z));
            continue;
          }
          if (rounds > 0) {
            interleaved_rounds(mesh, surf, cfg, isas, vname, threads, rounds, seconds);
            continue;
          }
          for (const auto& isa : isas)
            for (int nt : threads) {
              cfg.solver.allow_avx512 = isa == "avx512";
              cfg.solver.allow_avx2 = isa != "baseline";
              omp_set_num_threads(nt);
              cf::Simulation sim(mesh, surf, cfg);
              auto& s = sim.solver();
              s.step(3);  // warm-up (first contact rebuilds, page faults)
              s.reset_phase_times();
              const double c0 = cpu_seconds();
              double wall = 0;
              const int steps = step_for_seconds(s, seconds, 5, &wall);
              const double cpu = cpu_seconds() - c0;
              const auto& pt = s.phase_times();
              const double tot = pt.total() > 0 ? pt.total() : 1;
              const double rate = T * steps / wall;
              const int used =
                  min_tets_per_thread > 0
                      ? std::max(1, std::min<int>(nt, static_cast<int>(mesh.num_tets() / min_tets_per_thread)))
                      : nt;
              std::printf(
                  "PERFORMANCE tets=%d variant=%s threads=%d used=%d isa=%s colours=%d steps=%d tet_steps_per_s=%.4g "
                  "per_thread=%.4g per_cpu_s=%.4g bytes_per_tet=%.1f volumes=%.1f%% nodal=%.1f%% forces=%.1f%% "
                  "contact=%.1f%% update=%.1f%% rebuild=%.1f%% rebuilds=%d inverted=%d pairs_per_surf_vert=%.2f "
                  "estimate_over_state_bytes=%.3f\n",
                  mesh.num_tets(), vname.c_str(), nt, used, s.kernel_isa(), s.schedule().num_colours(), steps, rate,
                  rate / used, T * steps / cpu, static_cast<double>(s.state_bytes()) / T,
                  100 * pt[Phase::Volumes] / tot, 100 * pt[Phase::NodalJ] / tot, 100 * pt[Phase::Forces] / tot,
                  100 * pt[Phase::Contact] / tot, 100 * pt[Phase::Update] / tot, 100 * pt[Phase::Rebuild] / tot,
                  s.contact().num_rebuilds(), s.stats().inverted,
                  static_cast<double>(s.contact().num_pairs()) / surf.surface.num_vertices(),
                  static_cast<double>(
                      cf::estimate_solver_bytes(mesh.num_nodes(), mesh.num_tets(), surf.surface.num_vertices())) /
                      static_cast<double>(s.state_bytes()));
              std::fflush(stdout);
            }
        }
      }
    }
    if (interleave_sizes) interleaved_sizes(sized, threads, rounds, seconds);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_solver: %s\n", e.what());
    return 1;
  }
  return 0;
}
