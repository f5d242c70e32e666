#include "host/study/study_analysis.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "host/analysis/affine_fit.hpp"
#include "host/core/error.hpp"
#include "host/output/h5file.hpp"
#include "host/output/schema.hpp"
#include "host/study/member_files.hpp"
#include "host/study/member_identity.hpp"

namespace cf {
namespace fs = std::filesystem;
using analysis::TextureKind;
using h5::ComparisonStatus;

namespace {

MatX3r map_back(const MatX3r& Y, const Member& m) {
  const Eigen::Matrix3d Mi = m.M().inverse();
  MatX3r out(Y.rows(), 3);
  for (Eigen::Index i = 0; i < Y.rows(); ++i) out.row(i) = (Mi * Y.row(i).transpose()).transpose();
  return out;
}

template <class M>
std::vector<double> flat(const M& x) {
  return std::vector<double>(x.data(), x.data() + x.size());
}

// Adds the member's name to a DataError that does not already carry it.
[[noreturn]] void rethrow_naming(const DataError& e, const Member& m) {
  const std::string what = e.what();
  if (what.find(m.name()) != std::string::npos) throw e;
  throw DataError(e.kind(), fmt::format("member {} ({}): {}", m.index, m.name(), what));
}

// One texture's grids: each member's arrays placed at its (step, a, b) cells.
h5::StudySummaryTexture summary_texture(const StudyConfig& cfg, const std::string& tn,
                                        const std::vector<Member>& members,
                                        const std::vector<h5::StudyMemberRecord>& recs, size_t ns) {
  const size_t nm = members.size(), cells = ns * nm;
  // Row-major over (step, axes...): the member index is row-major over the axes.
  auto cell = [&](const Member& m, size_t s) { return s * nm + static_cast<size_t>(m.index); };
  std::vector<const h5::StudyMemberTexture*> tex;
  for (size_t i = 0; i < members.size(); ++i) {
    const auto& ts = recs[i].textures;
    const auto it = std::find_if(ts.begin(), ts.end(), [&](const auto& t) { return t.name == tn; });
    if (it == ts.end())
      throw DataError(
          "stale-member",
          fmt::format("{}: member {} ({}) has no {} analysis; delete the file to recompute it",
                      member_analysis_path(cfg.out_dir, members[i]).string(), members[i].index, members[i].name(), tn));
    tex.push_back(&*it);
  }
  auto tgrid = [&](std::vector<double> h5::StudyMemberTexture::*field) {
    std::vector<double> g(cells, NAN);
    for (size_t i = 0; i < members.size(); ++i)
      for (size_t s = 0; s < ns; ++s) g[cell(members[i], s)] = (tex[i]->*field)[s];
    return g;
  };
  h5::StudySummaryTexture t;
  t.name = tn;
  t.corr_plain = tgrid(&h5::StudyMemberTexture::corr);
  t.corr_area = tgrid(&h5::StudyMemberTexture::corr_area);
  t.corr_reverse_plain = tgrid(&h5::StudyMemberTexture::corr_rev);
  t.corr_reverse_area = tgrid(&h5::StudyMemberTexture::corr_rev_area);
  t.flipped_area_fraction = tgrid(&h5::StudyMemberTexture::flipped_area_fraction);
  t.degree = tgrid(&h5::StudyMemberTexture::degree);
  t.status.assign(cells, ComparisonStatus::Other);
  t.selection.assign(cells * 3, 0);
  for (size_t i = 0; i < members.size(); ++i)
    for (size_t s = 0; s < ns; ++s) {
      const size_t c = cell(members[i], s);
      t.status[c] = tex[i]->status[s];
      for (size_t q = 0; q < 3; ++q) t.selection[c * 3 + q] = tex[i]->selection[s * 3 + q];
    }
  return t;
}

}  // namespace

ComparisonStatus comparison_status(const analysis::CompareResult& r) {
  if (r.a.status != "OK") return h5::status_from_name(r.a.status);
  if (r.b.status != "OK") return h5::status_from_name(r.b.status);
  if (r.r_ab.ok && r.r_ba.ok) return ComparisonStatus::Ok;
  return h5::status_from_name(r.r_ab.status);
}

bool render_member(const StudyConfig& cfg, const Member& m) {
  if (!cfg.render) return false;
  auto pick = [](const std::vector<double>& v, double x, double ref) {
    return x == v.front() || x == v.back() || std::abs(x - ref) < 1e-12 * std::max(1.0, std::abs(ref));
  };
  const std::vector<GridAxis> axes = cfg.grid.all_axes();
  for (size_t i = 0; i < axes.size(); ++i)
    if (!pick(axes[i].values, m.values[i], cfg.grid.reference.empty() ? 1.0 : cfg.grid.reference[i])) return false;
  return true;
}

h5::StudyMemberRecord analyse_member(const StudyConfig& cfg, const StudyPrepared& p, const Member& m, const Member& ref,
                                     bool render, bool reference_render) {
  auto R = h5::File::open_read(member_result_path(cfg.out_dir, ref));
  auto F = h5::File::open_read(member_result_path(cfg.out_dir, m));
  const MatX3i tri = h5::read_surface_group(R).triangles_local;
  // Snapshot s of the member against snapshot s of the reference: the same step, or the same
  // model time when an axis changes dt (host/study/member_identity.hpp, MemberRun).
  const auto& steps = p.runs.at(static_cast<size_t>(m.index)).snapshot_steps;
  const auto& ref_steps = p.runs.at(static_cast<size_t>(ref.index)).snapshot_steps;
  if (ref_steps.size() != steps.size())
    throw DataError("stale-member", fmt::format("member {} ({}) has {} snapshots, the reference {}", m.index, m.name(),
                                                steps.size(), ref_steps.size()));
  // The reference is mapped back by its own M_ab^-1 when it is not a = b = 1.
  const bool ref_unperturbed = ref.a == 1.0 && ref.b == 1.0;
  const size_t nt = cfg.textures.size();
  h5::StudyMemberRecord a;
  a.a = m.a;
  a.b = m.b;
  a.steps.assign(steps.begin(), steps.end());
  a.textures.resize(nt);
  for (size_t k = 0; k < nt; ++k) a.textures[k].name = analysis::to_string(cfg.textures[k]);
  const auto R0 = h5::read_snapshot(R, 0, false), F0 = h5::read_snapshot(F, 0, false);
  const analysis::AffineFit fit0 = analysis::fit_affine(R0.surface_positions, F0.surface_positions);
  for (size_t s = 0; s < steps.size(); ++s) {
    const auto rs = h5::read_snapshot(R, ref_steps[s], false), ms = h5::read_snapshot(F, steps[s], false);
    const analysis::AffineDrift d =
        analysis::affine_drift(analysis::fit_affine(rs.surface_positions, ms.surface_positions), fit0);
    a.frob.push_back(d.frob_M);
    a.frob_A.push_back(d.frob_A);
    a.norm_b.push_back(d.norm_b);
    a.gi.push_back(ms.gi);
    SurfaceMesh SA{ref_unperturbed ? rs.surface_positions : map_back(rs.surface_positions, ref), tri,
                   "reference step " + std::to_string(ref_steps[s])};
    SurfaceMesh SB{map_back(ms.surface_positions, m), tri, m.name() + " step " + std::to_string(steps[s])};
    for (size_t k = 0; k < nt; ++k) {
      h5::StudyMemberTexture& t = a.textures[k];
      analysis::CompareOptions o = cfg.compare;
      o.texture = cfg.textures[k];
      o.descriptors = false;  // the member record keeps the correlations, not the descriptors
      analysis::CompareResult r;
      std::string status_text;
      ComparisonStatus status = ComparisonStatus::Other;
      try {
        r = analysis::compare_surfaces(SA, SB, o);
        status_text = r.status;
        status = comparison_status(r);
      } catch (const DataError& e) {
        // A surface the analysis refuses (e.g. self-touching after folding) is a status of this
        // member and step, not the end of the study.
        status_text = std::string("OTHER: ") + e.what();
        r.r_ab.r = r.r_ba.r = r.r_ab_weighted.r = r.r_ba_weighted.r = NAN;
      }
      // The paper's direction: the member's texture resampled onto the reference's sphere.
      t.corr.push_back(r.r_ba.r);
      t.corr_area.push_back(r.r_ba_weighted.r);
      t.corr_rev.push_back(r.r_ab.r);
      t.corr_rev_area.push_back(r.r_ab_weighted.r);
      t.status.push_back(status);
      for (int c = 0; c < 3; ++c) t.selection.push_back(r.b.selection.index[static_cast<size_t>(c)]);
      t.flipped_area_fraction.push_back(r.b.quality.flipped_area_fraction);
      t.degree.push_back(r.b.quality.degree);
      a.detail.push_back({static_cast<std::int64_t>(steps[s]), t.name, status_text, r.b.selection.index,
                          r.a.selection.index, static_cast<std::int64_t>(r.b.quality.flipped), r.b.quality.degree,
                          r.smooth_time});
      // The member's fold wavelength at this snapshot, from the last texture's comparison (the
      // member's A2 and sphere map do not depend on the compared texture).
      if (cfg.wavelength && k + 1 == nt) {
        // (No map, e.g. a NODAL status or a surface the analysis refused: status NO-MAP, NaN.)
        const analysis::FoldWavelength w = analysis::surface_wavelength(r.b, SB.F, o.wavelength);
        const bool ok = w.status == "OK" || w.status == "GATE";
        a.wavelength.push_back(ok ? w.wavelength : NAN);
        a.wavelength_degree.push_back(ok ? w.degree : 0);
      }
      const bool last = s + 1 == steps.size();
      if (last && render && k + 1 == nt) a.render = h5::StudyMemberSurface{flat(SB.V), flat(r.b.texture), t.name};
      // Eigenfunctions of the reference at the first snapshot after 0 ("smooth") and the last
      // ("folded"), from the last texture's comparison.
      if (reference_render && k + 1 == nt && (s == 1 || last) && r.a.eig.vectors.cols() >= 7) {
        const Eigen::Index nv = r.a.eig.vectors.rows();
        h5::StudyMemberEigen e;
        e.step = static_cast<std::int64_t>(steps[s]);
        e.eigenvectors.resize(static_cast<size_t>(6 * nv));
        for (int j = 0; j < 6; ++j)
          for (Eigen::Index i = 0; i < nv; ++i)
            e.eigenvectors[static_cast<size_t>(j * nv + i)] = r.a.eig.vectors(i, j + 1);
        e.positions = flat(SA.V);
        std::copy(r.a.selection.index.begin(), r.a.selection.index.end(), e.selected.begin());
        (s == 1 ? a.eigen_smooth : a.eigen_folded) = std::move(e);
      }
    }
  }
  return a;
}

void analyse_member_cached(const StudyConfig& cfg, const StudyPrepared& p, const Member& m, const Member& ref) {
  const fs::path out = member_analysis_path(cfg.out_dir, m);
  const bool render = render_member(cfg, m), reference_render = m.index == ref.index;
  const std::string mhash = member_run_hash(p, m), rhash = member_run_hash(p, ref);
  const std::string ahash = member_analysis_hash(mhash, rhash, cfg.toml_text, render, reference_render);
  if (member_matches(out, ahash)) return;
  try {
    h5::StudyMemberRecord rec = analyse_member(cfg, p, m, ref, render, reference_render);
    rec.identity = h5::StudyMemberIdentity{ahash, mhash, rhash};
    auto A = h5::File::create(out);
    h5::write_study_member(A, rec);
    A.commit();
  } catch (const DataError& e) {
    rethrow_naming(e, m);
  }
}

h5::StudySummaryRecord gather_summary(const StudyConfig& cfg, const StudyPrepared& p,
                                      const std::vector<Member>& members, const Member& ref) {
  const MemberRun& ref_run = p.runs.at(static_cast<size_t>(ref.index));
  const size_t nm = members.size(), ns = ref_run.snapshot_steps.size();
  const size_t cells = ns * nm;
  h5::StudySummaryRecord S;
  S.command_line = "cortexfold study " + cfg.source;
  S.omp_threads = omp_get_max_threads();
  S.config_toml = cfg.toml_text;
  S.config_json = sim_config_to_json(p.sim);
  S.study = cfg.name;
  if (cfg.grid.is_ab()) {
    S.grid_a = cfg.grid.a.values;
    S.grid_b = cfg.grid.b.values;
  }
  for (const GridAxis& a : cfg.grid.all_axes()) S.axes.push_back({a.key, a.values});
  S.combine = to_string(cfg.grid.combine);
  S.steps.assign(ref_run.snapshot_steps.begin(), ref_run.snapshot_steps.end());
  for (std::int64_t s : S.steps) S.t.push_back(static_cast<double>(s) * ref_run.dt);
  S.dt = ref_run.dt;
  S.reference_member = ref.index;
  for (const Member& m : members) {
    const MemberRun& r = p.runs.at(static_cast<size_t>(m.index));
    S.member_names.push_back(m.name());
    S.member_dt.push_back(r.dt);
    S.member_steps.insert(S.member_steps.end(), r.snapshot_steps.begin(), r.snapshot_steps.end());
  }

  std::vector<h5::StudyMemberRecord> recs;
  for (const Member& m : members) {
    const fs::path path = member_analysis_path(cfg.out_dir, m);
    try {
      recs.push_back(h5::read_study_member(h5::File::open_read(path)));
    } catch (const DataError& e) {
      rethrow_naming(e, m);
    }
    const auto& own = p.runs.at(static_cast<size_t>(m.index)).snapshot_steps;
    if (recs.back().steps != std::vector<std::int64_t>(own.begin(), own.end()))
      throw DataError("stale-member", fmt::format("{}: member {} ({}) was analysed at other snapshot steps than this "
                                                  "study's; delete the file to recompute it",
                                                  path.string(), m.index, m.name()));
    if (cfg.wavelength && recs.back().wavelength.size() != own.size())
      throw DataError("stale-member", fmt::format("{}: member {} ({}) has no fold wavelength ([analysis] "
                                                  "wavelength); delete the file to recompute it",
                                                  path.string(), m.index, m.name()));
  }
  auto cell = [&](const Member& m, size_t s) { return s * nm + static_cast<size_t>(m.index); };
  auto grid_of = [&](auto pick) {
    std::vector<double> g(cells, NAN);
    for (size_t i = 0; i < members.size(); ++i) {
      const std::vector<double>& v = pick(recs[i]);
      for (size_t s = 0; s < ns; ++s) g[cell(members[i], s)] = v[s];
    }
    return g;
  };
  S.frob = grid_of([](const h5::StudyMemberRecord& r) -> const std::vector<double>& { return r.frob; });
  S.frob_A = grid_of([](const h5::StudyMemberRecord& r) -> const std::vector<double>& { return r.frob_A; });
  S.norm_b = grid_of([](const h5::StudyMemberRecord& r) -> const std::vector<double>& { return r.norm_b; });
  S.gi = grid_of([](const h5::StudyMemberRecord& r) -> const std::vector<double>& { return r.gi; });
  if (cfg.wavelength) {
    S.wavelength = grid_of([](const h5::StudyMemberRecord& r) -> const std::vector<double>& { return r.wavelength; });
    S.wavelength_degree =
        grid_of([](const h5::StudyMemberRecord& r) -> const std::vector<double>& { return r.wavelength_degree; });
  }
  for (TextureKind tk : cfg.textures)
    S.textures.push_back(summary_texture(cfg, analysis::to_string(tk), members, recs, ns));
  for (size_t i = 0; i < members.size(); ++i) S.members.emplace_back(members[i].name(), recs[i].detail);
  // Figure data: the surfaces of the corner and centre members, the reference's eigenfunctions.
  auto R = h5::File::open_read(member_result_path(cfg.out_dir, ref));
  const MatX3i tri = h5::read_surface_group(R).triangles_local;
  S.triangles.assign(tri.data(), tri.data() + tri.size());
  S.render_step = ref_run.snapshot_steps.back();
  for (size_t i = 0; i < members.size(); ++i) {
    if (!recs[i].render) continue;
    S.render_members.push_back(
        {members[i].name(), members[i].a, members[i].b, recs[i].render->positions, recs[i].render->texture});
    S.render_texture = recs[i].render->texture_name;
  }
  const auto r = static_cast<size_t>(
      std::find_if(members.begin(), members.end(), [&](const Member& m) { return m.index == ref.index; }) -
      members.begin());
  S.eigen_smooth = recs[r].eigen_smooth;
  S.eigen_folded = recs[r].eigen_folded;
  record_member_hashes(
      S, members, [&](const Member& m) { return member_result_path(cfg.out_dir, m); },
      [&](const Member& m) { return member_analysis_path(cfg.out_dir, m); });
  return S;
}

fs::path write_summary(const fs::path& path, const h5::StudySummaryRecord& rec) {
  auto S = h5::File::create(path);
  h5::write_study_summary(S, rec);
  S.commit();
  return path;
}

// Comparisons without correlations are statuses of the summary, not errors; but a study where
// not one comparison gave a correlation (not even the reference with itself) has no result,
// and a partial failure is said, not left to be found in /status.
void report_failed_comparisons(const h5::StudySummaryRecord& s, const fs::path& summary) {
  std::map<std::string, long long> by_status;
  long long total = 0, failed = 0;
  std::string first;
  for (const auto& t : s.textures)
    for (h5::ComparisonStatus st : t.status) {
      ++total;
      if (st == h5::ComparisonStatus::Ok) continue;
      ++failed;
      ++by_status[std::string(h5::status_name(st))];
    }
  if (failed == 0) return;
  for (const auto& [name, detail] : s.members)
    for (const auto& d : detail)
      if (first.empty() && d.status != "OK")
        first = name + " step " + std::to_string(d.step) + " " + d.texture + ": " + d.status;
  std::string counts;
  for (const auto& [name, n] : by_status) counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", n, name);
  const std::string msg = fmt::format("{}: {} of {} comparisons gave no correlation ({}); the first: {}",
                                      summary.string(), failed, total, counts, first);
  if (failed == total)
    throw DataError("study-failed", msg + "; check [analysis] (eigenpairs, smooth_time) and the mesh");
  spdlog::warn("{} (see /status and /members_json)", msg);
}

}  // namespace cf
