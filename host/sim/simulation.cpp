#include "host/sim/simulation.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <set>

#include "host/core/error.hpp"
#include "host/mesh/row_kdtree.hpp"
#include "kernels/contact.hpp"

namespace cf {

std::vector<real_t> depth_to_surface_for_nodes(const MatX3r& nodes, const TetSurface& surf, bool exact,
                                               std::vector<SurfVertId>* nearest_vertex) {
  const MatX3r& SV = surf.surface.V;
  const MatX3i& SF = surf.surface.F;
  const index_t nn = static_cast<index_t>(nodes.rows());
  if (SV.rows() == 0) throw DataError("empty-surface", "the mesh has no boundary surface");
  RowCloud vc{&SV};
  RowKdTree<index_t> vtree(3, vc, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  vtree.buildIndex();
  MatX3r cent(SF.rows(), 3);
  real_t rmax = 0;
  for (Eigen::Index f = 0; f < SF.rows(); ++f) {
    const Eigen::RowVector3d c = (SV.row(SF(f, 0)) + SV.row(SF(f, 1)) + SV.row(SF(f, 2))) / 3.0;
    cent.row(f) = c;
    for (int k = 0; k < 3; ++k) rmax = std::max(rmax, (SV.row(SF(f, k)) - c).norm());
  }
  RowCloud fc{&cent};
  RowKdTree<index_t> ftree(3, fc, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  if (exact) ftree.buildIndex();
  std::vector<real_t> depth(static_cast<size_t>(nn));
  std::vector<SurfVertId> near(static_cast<size_t>(nn));
#pragma omp parallel
  {
    std::vector<std::pair<index_t, real_t>> found;
#pragma omp for schedule(static)
    for (index_t i = 0; i < nn; ++i) {
      const Vec3 p = nodes.row(i).transpose();
      index_t idx = 0;
      real_t d2 = 0;
      nanoflann::KNNResultSet<real_t, index_t> rs(1);
      rs.init(&idx, &d2);
      vtree.findNeighbors(rs, p.data(), nanoflann::SearchParams());
      near[static_cast<size_t>(i)] = SurfVertId(idx);
      real_t d = std::sqrt(d2);
      if (exact && SF.rows() > 0) {
        // any closer triangle has its centroid within d + rmax
        found.clear();
        const real_t R = d + rmax;
        ftree.radiusSearch(p.data(), R * R, found, nanoflann::SearchParams(32, 0, false));
        for (const auto& [f, dd] : found) {
          (void)dd;
          const auto cp = closest_point_on_triangle(p, SV.row(SF(f, 0)).transpose(), SV.row(SF(f, 1)).transpose(),
                                                    SV.row(SF(f, 2)).transpose());
          d = std::min(d, (cp.q - p).norm());
        }
      }
      depth[static_cast<size_t>(i)] = d;
    }
  }
  if (nearest_vertex) *nearest_vertex = std::move(near);
  return depth;
}

SolverMesh build_solver_mesh(const TetMesh& mesh, const TetSurface& surf, SimConfig& cfg, SimSetupInfo* info) {
  const index_t nn = mesh.num_nodes(), nt = mesh.num_tets();
  if (nn == 0 || nt == 0) throw DataError("empty-mesh", where(mesh.source) + "the mesh has no nodes or tets");
  if (static_cast<index_t>(surf.node_to_surf.size()) != nn || surf.vertex_normals.rows() != surf.surface.V.rows())
    throw std::invalid_argument("build_solver_mesh: surface does not belong to this mesh");
  SimSetupInfo inf;
  SolverMesh m;
  m.x0.resize(3 * static_cast<size_t>(nn));
  for (index_t i = 0; i < nn; ++i)
    for (int d = 0; d < 3; ++d) m.x0[3 * static_cast<size_t>(i) + d] = mesh.nodes(i, d);
  m.tets.resize(4 * static_cast<size_t>(nt));
  for (index_t e = 0; e < nt; ++e)
    for (int a = 0; a < 4; ++a) m.tets[4 * static_cast<size_t>(e) + a] = mesh.tets(e, a);
  std::vector<SurfVertId> csn;
  m.depth = depth_to_surface_for_nodes(mesh.nodes, surf, cfg.exact_depth, &csn);
  m.gr.resize(static_cast<size_t>(nn));
  m.node_normal.resize(3 * static_cast<size_t>(nn));
  for (index_t i = 0; i < nn; ++i) {
    m.gr[static_cast<size_t>(i)] = cfg.core.gr(mesh.nodes(i, 0), mesh.nodes(i, 1), mesh.nodes(i, 2));
    inf.core_nodes += m.gr[static_cast<size_t>(i)] == 0.0 ? 1 : 0;
    for (int d = 0; d < 3; ++d)
      m.node_normal[3 * static_cast<size_t>(i) + d] = surf.vertex_normals(csn[static_cast<size_t>(i)].v, d);
  }
  if (cfg.maps.any()) {
    NodeGrowthMaps gm = build_node_growth_maps(cfg.maps, mesh, surf, csn);
    m.alpha_scale = std::move(gm.alpha_scale);
    m.H_scale = std::move(gm.H_scale);
    inf.has_maps = true;
    inf.masked_vertices = gm.masked_vertices;
    inf.alpha_scale_min = gm.alpha_min;
    inf.alpha_scale_max = gm.alpha_max;
    inf.H_scale_min = gm.H_min;
    inf.H_scale_max = gm.H_max;
  }
  m.surf_to_node.resize(surf.surf_to_node.size());
  for (size_t s = 0; s < surf.surf_to_node.size(); ++s) m.surf_to_node[s] = surf.surf_to_node[s].v;
  m.surf_faces.resize(3 * static_cast<size_t>(surf.surface.F.rows()));
  for (Eigen::Index f = 0; f < surf.surface.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) m.surf_faces[3 * static_cast<size_t>(f) + k] = surf.surface.F(f, k);
  if (!(cfg.solver.a > 0)) {
    // model.md §2: (mean + min surface edge length) / 2 of the normalised mesh
    const MatX3r& V = surf.surface.V;
    const MatX3i& F = surf.surface.F;
    real_t sum = 0, mn = std::numeric_limits<real_t>::infinity();
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        const real_t l = (V.row(F(f, k)) - V.row(F(f, (k + 1) % 3))).norm();
        sum += l;
        mn = std::min(mn, l);
      }
    cfg.solver.a = 0.5 * (sum / static_cast<real_t>(3 * F.rows()) + mn);
    inf.a_estimated = true;
  }
  inf.a = cfg.solver.a;
  inf.min_depth = *std::min_element(m.depth.begin(), m.depth.end());
  inf.max_depth = *std::max_element(m.depth.begin(), m.depth.end());
  if (cfg.solver.contact.midplane && cfg.midplane_auto) {
    cfg.solver.contact.y_mid = 0.5 * (mesh.nodes.col(1).minCoeff() + mesh.nodes.col(1).maxCoeff());
  }
  inf.y_mid = cfg.solver.contact.y_mid;
  const real_t H0 = cfg.solver.growth.H(0.0);
  // Folds need the cortex resolved by about 1.5 surface elements across H (wavelength 4-6 H):
  // the embedded default mesh (edges 0.028 = H/1.5, a = 0.0224) folds to GI 1.56 by t = 0.49.
  inf.cortex_unresolved = H0 * inf.H_scale_min < 1.5 * cfg.solver.a;
  if (info) *info = inf;
  return m;
}

namespace {
// Setup warnings are about the mesh and the configuration, which the set-up probe, every
// member of an in-process study and the run itself share: each distinct message is logged once
// per process.
bool first_time(const std::string& msg) {
  static std::mutex m;
  static std::set<std::string> seen;
  const std::lock_guard<std::mutex> lock(m);
  return seen.insert(msg).second;
}
void warn_once(const std::string& msg) {
  if (first_time(msg)) spdlog::warn("{}", msg);
}
void info_once(const std::string& msg) {
  if (first_time(msg)) spdlog::info("{}", msg);
}
}  // namespace

SolverMesh Simulation::make_solver_mesh() {
  SolverMesh m = build_solver_mesh(mesh_, surf_, cfg_, &info_);
  depth_ = m.depth;
  return m;
}

Simulation::Simulation(const TetMesh& mesh, const SimConfig& cfg) : Simulation(mesh, extract_surface(mesh), cfg) {}

Simulation::Simulation(const TetMesh& mesh, TetSurface surf, const SimConfig& cfg)
    : mesh_(mesh), surf_(std::move(surf)), cfg_(cfg), solver_(make_solver_mesh(), cfg_.solver) {
  info_.stable = solver_.stable_step();
  info_.dt_above_stable = solver_.dt() > info_.stable.dt_cfl;
  if (info_.dt_above_stable) {
    const index_t tid = info_.stable.tet >= 0 && static_cast<size_t>(info_.stable.tet) < mesh_.tet_input_id.size()
                            ? mesh_.tet_input_id[static_cast<size_t>(info_.stable.tet)]
                            : info_.stable.tet;
    warn_once(fmt::format(
        "{}: dt = {:.4g} exceeds the stable step {:.4g} of the worst element (input tet {}, altitude {:.3g} vs "
        "a = {:.3g}); expect a blow-up near it: lower dt_factor (now {}) or improve the mesh",
        mesh_.source, solver_.dt(), info_.stable.dt_cfl, tid, info_.stable.min_altitude, cfg_.solver.a,
        cfg_.solver.dt_factor));
  }
  if (info_.cortex_unresolved)
    warn_once(fmt::format(
        "{}: H(0) = {:.3g}{} spans fewer than 1.5 element layers (1.5 a = {:.3g}); the cortex is "
        "not resolved and folds will be few and coarse: refine the mesh near the surface "
        "(cortexfold mesh)",
        mesh_.source, cfg_.solver.growth.H(0.0) * info_.H_scale_min,
        info_.H_scale_min != 1.0
            ? fmt::format(" (the thinnest, H0 x the smallest growth.H_map multiplier {:.3g})", info_.H_scale_min)
            : std::string(),
        1.5 * cfg_.solver.a));
  if (info_.has_maps)
    info_once(
        fmt::format("{}: regional growth: alpha multiplier in [{:.4g}, {:.4g}] ({} surface vertices masked), "
                    "H multiplier in [{:.4g}, {:.4g}], smoothing radius {:.4g}",
                    mesh_.source, info_.alpha_scale_min, info_.alpha_scale_max, info_.masked_vertices,
                    info_.H_scale_min, info_.H_scale_max, cfg_.maps.smoothing_radius));
}

void Simulation::check_step_or_throw() const {
  const StepStats& st = solver_.stats();
  const auto& x = solver_.x();
  const auto& v = solver_.v();
  const std::int64_t step = solver_.step_count();
  const real_t t = solver_.time();
  auto input_node = [&](index_t i) {
    return static_cast<size_t>(i) < mesh_.node_input_id.size() ? mesh_.node_input_id[static_cast<size_t>(i)] : i;
  };
  if (st.nonfinite > 0) {
    index_t bad = 0;
    for (index_t i = 0; i < solver_.num_nodes(); ++i) {
      bool ok = true;
      for (int d = 0; d < 3; ++d)
        ok = ok && std::isfinite(x[3 * static_cast<size_t>(i) + d]) && std::isfinite(v[3 * static_cast<size_t>(i) + d]);
      if (!ok) {
        bad = i;
        break;
      }
    }
    throw NumericalError(fmt::format(
        "{}: step {} (t = {:.6g}): position/velocity of node {} (input id) is NaN/Inf ({} nodes); the explicit step "
        "is unstable: lower dt_factor (now {}) or check the mesh quality near that node",
        mesh_.source, step, t, input_node(bad), st.nonfinite, cfg_.solver.dt_factor));
  }
  if (!(st.min_nodal_J > 0)) {
    const auto& J = solver_.nodal_J();
    const index_t bad = static_cast<index_t>(std::min_element(J.begin(), J.end()) - J.begin());
    throw NumericalError(fmt::format(
        "{}: step {} (t = {:.6g}): nodal volume of node {} (input id) is inverted (J = {:.3g}); {} tets inverted: "
        "lower dt_factor (now {}), raise the contact stiffness (contact.kc_factor) or the damping",
        mesh_.source, step, t, input_node(bad), J[static_cast<size_t>(bad)], st.inverted, cfg_.solver.dt_factor));
  }
  const real_t vmax = cfg_.runaway_cells_per_step * cfg_.solver.a / solver_.dt();
  if (st.max_speed > vmax) {
    index_t bad = 0;
    real_t best = -1;
    for (index_t i = 0; i < solver_.num_nodes(); ++i) {
      const size_t I = 3 * static_cast<size_t>(i);
      const real_t s2 = v[I] * v[I] + v[I + 1] * v[I + 1] + v[I + 2] * v[I + 2];
      if (s2 > best) {
        best = s2;
        bad = i;
      }
    }
    throw NumericalError(fmt::format(
        "{}: step {} (t = {:.6g}): node {} (input id) moves {:.3g} mesh spacings per step (limit {}); the run is "
        "blowing up: lower dt_factor (now {}) or check the mesh quality near that node",
        mesh_.source, step, t, input_node(bad), std::sqrt(best) * solver_.dt() / cfg_.solver.a,
        cfg_.runaway_cells_per_step, cfg_.solver.dt_factor));
  }
}

void Simulation::step(int n) {
  // step in chunks so a blow-up is caught on the step where it happens
  for (int done = 0; done < n;) {
    const int k = solver_.step(1);
    done += k;
    check_step_or_throw();
  }
}

MatX3r Simulation::node_positions() const {
  MatX3r X(solver_.num_nodes(), 3);
  const auto& x = solver_.x();
  for (index_t i = 0; i < solver_.num_nodes(); ++i)
    for (int d = 0; d < 3; ++d) X(i, d) = x[3 * static_cast<size_t>(i) + d];
  return X;
}

MatX3r Simulation::surface_positions() const {
  const auto& x = solver_.x();
  MatX3r X(static_cast<Eigen::Index>(surf_.surf_to_node.size()), 3);
  for (size_t s = 0; s < surf_.surf_to_node.size(); ++s)
    for (int d = 0; d < 3; ++d)
      X(static_cast<Eigen::Index>(s), d) = x[3 * static_cast<size_t>(surf_.surf_to_node[s].v) + d];
  return X;
}

SurfaceMesh Simulation::current_surface() const {
  SurfaceMesh s;
  s.V = surface_positions();
  s.F = surf_.surface.F;
  s.source = mesh_.source + " (t = " + fmt::format("{:.6g}", time()) + ")";
  return s;
}

}  // namespace cf
