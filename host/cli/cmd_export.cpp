// `cortexfold export RESULT.h5 -o DIR [--format gifti,vtu,off,stl,xdmf] [--step N,.. | --t T,..]
//  [--units input|normalised] [--hemisphere lh|rh|both|STRUCTURE] [--stem NAME] [--volume]` (and the global -q/-v)
// Writes the snapshots of a simulation result (simulate, analyze, a study's members/<name>.h5)
// as files other tools open (host/io/export.hpp, docs/export.md): every snapshot unless
// --step/--t choose some, named <stem>_step<N>.<ext>. Positions in the input file's units and
// frame (x = c + s R x', the /mesh/normalization record) unless --units normalised. Textures
// per vertex: displacement_magnitude (|x - x at the first snapshot|, length) and, where
// `cortexfold analyze` has run, A1 (radians), A1_curv and A2 (1/length), <texture>_smoothed;
// VTU also has the vector displacement. GIFTI: AnatomicalStructurePrimary from --hemisphere
// (default both: Cortex, the whole cortex the model simulates), AnatomicalStructureSecondary
// Pial, intents NIFTI_INTENT_SHAPE for the curvature-like textures (A1, A1_curv, A2, smoothed)
// and NIFTI_INTENT_NONE for displacement_magnitude, and where the analysis stored a sphere map
// <stem>_step<N>.sphere.surf.gii (GeometricType Spherical, the unit sphere). xdmf writes <stem>.xdmf, the XDMF view of
// the result file (its datasets referenced, nothing copied; normalised units).
// Model fields (model.md §3), recomputed from the result's reference mesh, perturbation and
// resolved configuration (/config/json) exactly as the run derived them: depth y (distance of
// a node to the surface at t = 0, output length unit) and cortex = 1 where y < H(0) (the
// growing layer), 0 elsewhere; on the surface textures depth = 0 and cortex = 1 at every
// vertex. --volume also writes the tet volume of every chosen snapshot, <stem>_step<N>.volume.vtu
// + <stem>.volume.pvd: point data depth, cortex, displacement; cell data domain and the
// tangential growth factor g = 1 + gm alpha(t), gm = grbar / (1 + exp(sharpness (ybar/H(t) - 1)))
// with the snapshot's alpha and H. The volume's node positions are those stored by
// `simulate --snapshot-nodes`; step 0 is the reference mesh (M_ab applied) when they are absent.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "host/cli/commands.hpp"
#include "host/core/error.hpp"
#include "host/core/log.hpp"
#include "host/core/output_path.hpp"
#include "host/io/export.hpp"
#include "host/io/xdmf.hpp"
#include "host/io/xdmf_physical.hpp"
#include "host/output/h5file.hpp"
#include "host/output/result.hpp"
#include "host/output/schema.hpp"
#include "host/output/surface_analysis.hpp"
#include "host/sim/sim_config.hpp"
#include "host/sim/simulation.hpp"

namespace cf::cli {
namespace {
namespace fs = std::filesystem;

struct ExportArgs {
  std::string file, out, formats = "gifti,vtu", units = "input", stem, hemisphere = "both";
  std::vector<long long> steps;
  std::vector<double> times;
  bool quiet = false, volume = false;
};

// The snapshots to export: all, or those named by --step (exact) and --t (the snapshot nearest
// to T, within half its time step).
std::vector<std::int64_t> select_steps(const h5::File& f, const ExportArgs& a) {
  const std::vector<std::int64_t> all = h5::list_snapshots(f);
  if (all.empty()) throw DataError("h5-missing", a.file + ": the result has no snapshots to export");
  if (a.steps.empty() && a.times.empty()) return all;
  std::string have;
  for (std::size_t i = 0; i < all.size() && i < 20; ++i) have += (i ? " " : "") + std::to_string(all[i]);
  if (all.size() > 20) have += " ...";
  std::vector<std::int64_t> out;
  for (long long s : a.steps) {
    if (!std::binary_search(all.begin(), all.end(), static_cast<std::int64_t>(s)))
      throw UsageError(fmt::format("--step {}: {} has no snapshot at that step (steps stored: {})", s, a.file, have));
    out.push_back(s);
  }
  for (double t : a.times) {
    if (!std::isfinite(t)) throw UsageError(fmt::format("--t {}: give a finite model time", t));
    std::int64_t best = all.front();
    double best_d = INFINITY, best_dt = 0;
    std::string times;
    for (std::int64_t s : all) {
      const std::string g = h5::snapshot_group_name(s);
      const double ts = f.attr_double(g, "t");
      if (times.size() < 200) times += fmt::format("{}{:.6g}", times.empty() ? "" : " ", ts);
      if (std::abs(ts - t) < best_d) {
        best_d = std::abs(ts - t);
        best = s;
        best_dt = f.attr_double(g, "dt");
      }
    }
    if (!(best_d <= 0.5 * best_dt))
      throw UsageError(
          fmt::format("--t {}: {} has no snapshot within half a time step of it (times stored: {})", t, a.file, times));
    out.push_back(best);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void refuse_other_kinds(const h5::File& f, const std::string& file) {
  if (f.exists("/mesh/surface/nodes") && f.exists("/mesh/normalization/center")) return;
  if (f.exists("/render") || f.exists("/detail_json"))
    throw DataError("h5-schema", file +
                                     ": a study member analysis file, which holds no surface triangles; export the "
                                     "member's result, <study>/members/<name>.h5");
  throw DataError("h5-schema", file +
                                   ": not a simulation result (no /mesh/surface or /mesh/normalization); export "
                                   "takes the file of `cortexfold simulate --out`, analyze, or a study's members/*.h5");
}

// What the run derived from its reference mesh (host/sim/simulation.hpp), recomputed: per node
// depth y (normalised) and core mask gr, for the anatomy the run simulated (M_ab applied).
struct ModelFields {
  std::vector<double> depth, gr;
  double H0 = 0;          ///< H(0), normalised
  double sharpness = 10;  ///< of gm
  MatX3r nodes;           ///< reference nodes with M_ab applied (normalised)
};

// The resolved configuration recorded in /config/json, back into a SimConfig: every recorded
// key through the TOML reader (validated, unknown keys refused naming the file).
SimConfig recorded_config(const h5::File& f, const std::string& file) {
  const std::string json = h5::read_config(f).json;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json);
  } catch (const nlohmann::json::exception& e) {
    throw DataError("h5-schema", file + ": /config/json is not JSON (" + e.what() + ")");
  }
  if (!j.is_object()) throw DataError("h5-schema", file + ": /config/json is not a JSON object");
  std::string toml;
  for (const auto& [section, keys] : j.items()) {
    if (section == "derived" || !keys.is_object()) continue;
    toml += "[" + section + "]\n";
    for (const auto& [key, v] : keys.items()) toml += key + " = " + v.dump() + "\n";
  }
  SimConfig cfg;
  apply_toml_text(toml, file + ":/config/json", cfg);
  return cfg;
}

ModelFields model_fields(const h5::File& f, const h5::StoredMesh& m, const std::string& file) {
  const SimConfig cfg = recorded_config(f, file);
  ModelFields mf;
  TetMesh mesh = m.mesh;
  const Eigen::Matrix3d M = h5::has_perturbation(f) ? h5::read_perturbation(f).M : Eigen::Matrix3d::Identity();
  for (Eigen::Index i = 0; i < mesh.nodes.rows(); ++i)
    mesh.nodes.row(i) = (M * mesh.nodes.row(i).transpose()).transpose();
  const TetSurface surf = extract_surface(mesh);
  mf.depth = depth_to_surface_for_nodes(mesh.nodes, surf, cfg.exact_depth, nullptr);
  mf.gr.resize(mf.depth.size());
  for (Eigen::Index i = 0; i < mesh.nodes.rows(); ++i)
    mf.gr[static_cast<std::size_t>(i)] = cfg.core.gr(mesh.nodes(i, 0), mesh.nodes(i, 1), mesh.nodes(i, 2));
  mf.H0 = cfg.solver.growth.H(0.0);
  mf.sharpness = cfg.solver.growth.sharpness;
  mf.nodes = std::move(mesh.nodes);
  return mf;
}

// The steps among `steps` whose snapshot has no node positions (step 0 needs none: it is the
// reference mesh).
std::vector<std::int64_t> steps_without_nodes(const h5::File& f, const std::vector<std::int64_t>& steps) {
  std::vector<std::int64_t> out;
  for (std::int64_t s : steps)
    if (s != 0 && !f.exists(h5::snapshot_group_name(s) + "/node_positions")) out.push_back(s);
  return out;
}

void run_export(const ExportArgs& a) {
  const std::vector<ExportFormat> formats = parse_export_formats(a.formats, "--format");
  if (a.units != "input" && a.units != "normalised" && a.units != "normalized")
    throw UsageError("--units '" + a.units + "': give input (the input file's units and frame) or normalised");
  const bool input_units = a.units == "input";
  ExportGifti gifti;
  gifti.structure = gifti_structure_name(a.hemisphere);  // UsageError listing the names
  const fs::path dir = a.out;
  {
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
      throw UsageError("--out " + dir.string() + ": exists and is not a folder; give a folder for the exported files");
  }
  const h5::File f = h5::File::open_read(a.file);
  refuse_other_kinds(f, a.file);
  const std::vector<std::int64_t> steps = select_steps(f, a);
  const std::string stem = a.stem.empty() ? fs::path(a.file).stem().string() : a.stem;
  if (stem.empty() || stem.find('/') != std::string::npos)
    throw UsageError("--stem '" + stem + "': give a file name stem without '/'");

  const bool want_vtu = std::find(formats.begin(), formats.end(), ExportFormat::Vtu) != formats.end();
  const bool want_xdmf = std::find(formats.begin(), formats.end(), ExportFormat::Xdmf) != formats.end();
  // A sphere map is exported where the analysis of the step stored one (with the right length,
  // checked when it is read).
  const auto has_sphere = [&](std::int64_t s) {
    return h5::has_snapshot_analysis(f, s) && f.exists(h5::snapshot_analysis_group(s) + "/sphere/coords");
  };
  std::vector<CommandPath> outputs;
  for (std::int64_t s : steps)
    for (ExportFormat fm : formats)
      for (const fs::path& p : export_files(dir, stem, s, fm, true, has_sphere(s))) outputs.push_back({p, "--out", ""});
  const fs::path pvd = dir / (stem + ".pvd"), xdmf = dir / (stem + ".xdmf"), vpvd = dir / (stem + ".volume.pvd");
  if (want_vtu) outputs.push_back({pvd, "--out", ""});
  if (a.volume) {
    const std::vector<std::int64_t> missing = steps_without_nodes(f, steps);
    if (!missing.empty()) {
      std::string list;
      for (std::size_t i = 0; i < missing.size() && i < 10; ++i) list += (i ? " " : "") + std::to_string(missing[i]);
      if (missing.size() > 10) list += " ...";
      throw DataError(
          "h5-missing",
          fmt::format("{}: --volume: the snapshot(s) at step {} store no node positions (only the surface); "
                      "the volume is stored by `cortexfold simulate --snapshot-nodes`: rerun with it, or "
                      "export the volume at --step 0 (the reference mesh)",
                      a.file, list));
    }
    for (std::int64_t s : steps) outputs.push_back({export_volume_file(dir, stem, s), "--out", ""});
    outputs.push_back({vpvd, "--out", ""});
  }
  const fs::path xdmf_input = input_frame_xdmf_path(dir / (stem + ".h5"));
  if (want_xdmf) outputs.push_back({xdmf, "--out", ""});
  if (want_xdmf && input_units) outputs.push_back({xdmf_input, "--out", ""});
  {
    std::error_code ec;
    if (!fs::exists(dir, ec)) {
      fs::create_directories(dir, ec);
      if (ec) throw IoError("--out " + dir.string() + ": cannot create the folder (" + ec.message() + ")");
    }
  }
  check_output_paths(outputs, {{a.file, "result file", ""}});

  const h5::StoredMesh mesh = h5::read_mesh_group(f);
  Normalization norm = mesh.norm;
  const h5::InputFrame frame = h5::read_input_frame(f, &norm);
  const h5::StoredSurface surf = h5::read_surface_group(f);
  const double length_factor = input_units ? norm.scale : 1.0;  // output length per stored length
  const auto to_output = [&](MatX3r x) {
    if (input_units) denormalize_positions(x, norm);
    return x;
  };
  // Displacements are taken from the first snapshot of the file (step 0 for simulate).
  const std::int64_t first = h5::list_snapshots(f).front();
  const MatX3r x0 = to_output(h5::read_snapshot(f, first, false).surface_positions);
  const ModelFields mf = model_fields(f, mesh, a.file);
  std::vector<double> cortex(mf.depth.size());
  for (std::size_t i = 0; i < cortex.size(); ++i) cortex[i] = mf.depth[i] < mf.H0 ? 1.0 : 0.0;
  // The volume's displacements: from the node positions of the first snapshot, else the
  // reference nodes (step 0).
  MatX3r v0;
  if (a.volume) {
    const h5::SnapshotRecord s0 = h5::read_snapshot(f, first, true);
    v0 = to_output(s0.node_positions.rows() > 0 ? s0.node_positions : mf.nodes);
  }
  std::vector<std::pair<double, fs::path>> vseries;

  std::vector<std::pair<double, fs::path>> series;
  std::size_t nfiles = 0;
  for (std::int64_t s : steps) {
    const h5::SnapshotRecord snap = h5::read_snapshot(f, s, a.volume);
    ExportFrame fr;
    fr.step = s;
    fr.t = snap.t;
    fr.surface.V = to_output(snap.surface_positions);
    fr.surface.F = surf.triangles_local;
    fr.gifti = gifti;
    const MatX3r d = fr.surface.V - x0;
    SurfaceTexture mag{"displacement_magnitude", std::vector<double>(static_cast<std::size_t>(d.rows()))};
    for (Eigen::Index i = 0; i < d.rows(); ++i) mag.values[static_cast<std::size_t>(i)] = d.row(i).norm();
    fr.textures.push_back(std::move(mag));
    fr.intents.push_back(GiftiIntent::None);
    fr.vectors.emplace_back("displacement", d);
    {
      SurfaceTexture depth{"depth", {}}, cx{"cortex", {}};
      for (NodeId n : surf.surf_to_node) {
        depth.values.push_back(mf.depth[static_cast<std::size_t>(n.v)] * length_factor);
        cx.values.push_back(cortex[static_cast<std::size_t>(n.v)]);
      }
      fr.textures.push_back(std::move(depth));
      fr.intents.push_back(GiftiIntent::None);
      fr.textures.push_back(std::move(cx));
      fr.intents.push_back(GiftiIntent::None);
    }
    if (h5::has_snapshot_analysis(f, s)) {
      const h5::SnapshotAnalysisRecord ar = h5::read_snapshot_analysis(f, s);
      if (ar.analysis && ar.analysis->a1.size() == fr.surface.V.rows()) {
        const h5::SurfaceAnalysisRecord& r = *ar.analysis;
        // A1 is an angle; A1_curv and A2 are curvatures, 1/length: scaled to the output length.
        const auto tex = [&](const std::string& name, const Eigen::VectorXd& v, double factor) {
          SurfaceTexture t{name, std::vector<double>(v.data(), v.data() + v.size())};
          for (double& x : t.values) x *= factor;
          fr.textures.push_back(std::move(t));
          fr.intents.push_back(GiftiIntent::Shape);  // curvature-like: a measure of the surface's shape
        };
        tex("A1", r.a1, 1.0);
        tex("A1_curv", r.a1_curv, 1.0 / length_factor);
        tex("A2", r.a2, 1.0 / length_factor);
        if (r.texture_smoothed.size() == r.a1.size())
          tex(r.texture + "_smoothed", r.texture_smoothed, r.texture == "A1" ? 1.0 : 1.0 / length_factor);
        if (r.sphere.rows() == fr.surface.V.rows()) fr.sphere = r.sphere;
      }
    }
    for (ExportFormat fm : formats) {
      const std::vector<fs::path> written = write_export_frame(fr, fm, dir, stem);
      nfiles += written.size();
      if (fm == ExportFormat::Vtu) series.emplace_back(fr.t, written.front());
    }
    if (a.volume) {
      ExportVolumeFrame vf;
      vf.step = s;
      vf.t = snap.t;
      vf.mesh.tets = mesh.mesh.tets;
      vf.mesh.tet_domain = mesh.mesh.tet_domain;
      vf.mesh.nodes = to_output(snap.node_positions.rows() > 0 ? snap.node_positions : mf.nodes);
      const std::size_t nn = mf.depth.size();
      MeshField dep{"depth", 1, std::vector<double>(nn)}, cx{"cortex", 1, cortex}, disp{"displacement", 3, {}};
      for (std::size_t i = 0; i < nn; ++i) dep.data[i] = mf.depth[i] * length_factor;
      disp.data.resize(3 * nn);
      for (std::size_t i = 0; i < nn; ++i)
        for (int k = 0; k < 3; ++k)
          disp.data[3 * i + static_cast<std::size_t>(k)] =
              vf.mesh.nodes(static_cast<Eigen::Index>(i), k) - v0(static_cast<Eigen::Index>(i), k);
      // g of model.md §3 at this snapshot's alpha(t) and H(t) (the values the run recorded).
      const Eigen::Index nt = vf.mesh.tets.rows();
      MeshField g{"g", 1, std::vector<double>(static_cast<std::size_t>(nt))};
      for (Eigen::Index e = 0; e < nt; ++e) {
        double ybar = 0, grbar = 0;
        for (int k = 0; k < 4; ++k) {
          const auto n = static_cast<std::size_t>(vf.mesh.tets(e, k));
          ybar += 0.25 * mf.depth[n];
          grbar += 0.25 * mf.gr[n];
        }
        const double gm = grbar / (1.0 + std::exp(mf.sharpness * (ybar / snap.H - 1.0)));
        g.data[static_cast<std::size_t>(e)] = 1.0 + gm * snap.alpha;
      }
      vf.point_data = {std::move(dep), std::move(cx), std::move(disp)};
      vf.cell_data = {std::move(g)};
      vseries.emplace_back(vf.t, write_export_volume(vf, dir, stem));
      ++nfiles;
    }
  }
  if (a.volume) {
    write_pvd(vpvd, vseries);
    ++nfiles;
  }
  if (want_vtu) {
    write_pvd(pvd, series);
    ++nfiles;
  }
  if (want_xdmf) {
    const h5::ResultXdmf view = h5::result_xdmf(f);
    write_xdmf(xdmf, a.file, view.entities, view.comment);
    ++nfiles;
    if (input_units) {
      write_xdmf_input_frame(xdmf_input, a.file, view.entities,
                             "positions in the input's units (" + frame.units + ") and frame of " + frame.file +
                                 ": x = c + s R x' of the stored x'; " + view.comment,
                             xdmf_input_frame(norm));
      ++nfiles;
    }
  }
  if (!a.quiet) {
    std::string names;
    for (ExportFormat fm : formats) names += (names.empty() ? "" : ",") + std::string(export_format_name(fm));
    const std::string units =
        input_units ? (frame.units == "unknown" ? std::string("the input's units (unknown unit) and frame of ")
                                                : "the input's " + frame.units + " and frame of ") +
                          frame.file
                    : std::string("normalised units");
    if (a.volume) names += ",volume";
    fmt::print("exported {} snapshot(s) of {} to {}: {} files ({}) in {}{}\n", steps.size(), a.file, dir.string(),
               nfiles, names, units,
               want_xdmf && input_units
                   ? "; the .xdmf references the HDF5 datasets in normalised units, the .physical.xdmf the same in "
                     "input units (ParaView: open it with the XDMF Reader)"
                   : "");
    const bool want_gifti = std::find(formats.begin(), formats.end(), ExportFormat::Gifti) != formats.end();
    if (want_gifti && input_units && frame.units != "mm")
      fmt::print(stderr,
                 "cortexfold: note: GIFTI readers (Workbench, FreeSurfer) take coordinates as mm; {} records its "
                 "input's unit as {}: for a mesh in mm run `cortexfold simulate ... --input-units mm`\n",
                 a.file, frame.units);
  }
}

}  // namespace

void register_export(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  auto* sub = app.add_subcommand(
      "export", "write the snapshots of a result as GIFTI, VTU + PVD, OFF, STL or XDMF for ParaView, Workbench, ...");
  sub->add_option("result", args->file, "result file (simulate --out, after analyze, or a study's members/<name>.h5)")
      ->required();
  sub->add_option("-o,--out", args->out, "output folder (created when missing)")->required();
  sub->add_option("--format", args->formats,
                  "comma-separated formats: gifti (.surf.gii + .shape.gii), vtu (+ .pvd time series), off, stl "
                  "(binary), xdmf (view of the HDF5 file); default gifti,vtu");
  sub->add_option("--step", args->steps, "export only these snapshot steps (comma-separated)")->delimiter(',');
  sub->add_option("--t", args->times, "export only the snapshots at these model times (comma-separated)")
      ->delimiter(',');
  sub->add_option("--units", args->units,
                  "input: the input file's units and frame (default); normalised: the model's (largest half-extent 1)");
  sub->add_option("--hemisphere", args->hemisphere,
                  "GIFTI AnatomicalStructurePrimary: lh, rh, both (Cortex; default) or a GIFTI/Workbench structure "
                  "name (CortexLeft, ...)");
  sub->add_option("--stem", args->stem, "file name stem (default: the result file's)");
  sub->add_flag("--volume", args->volume,
                "also write the tet volume of each snapshot as <stem>_step<N>.volume.vtu + <stem>.volume.pvd (node "
                "depth, cortex, displacement; tet growth factor g); needs a result of `simulate --snapshot-nodes` "
                "(or --step 0)");
  sub->callback([args] {
    args->quiet = !log::show_info();  // -q/--quiet, CORTEXFOLD_LOG_LEVEL (host/core/log.hpp)
    run_export(*args);
  });
}

}  // namespace cf::cli
