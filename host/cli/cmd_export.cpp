// `cortexfold export RESULT.h5 -o DIR [--format gifti,vtu,off,stl,xdmf] [--step N,.. | --t T,..]
//  [--units input|normalised] [--hemisphere lh|rh|both|STRUCTURE] [--stem NAME]` (and the global -q/-v)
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
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include "host/cli/commands.hpp"
#include "host/core/error.hpp"
#include "host/core/log.hpp"
#include "host/core/output_path.hpp"
#include "host/io/export.hpp"
#include "host/io/xdmf.hpp"
#include "host/output/h5file.hpp"
#include "host/output/result.hpp"
#include "host/output/schema.hpp"
#include "host/output/surface_analysis.hpp"

namespace cf::cli {
namespace {
namespace fs = std::filesystem;

struct ExportArgs {
  std::string file, out, formats = "gifti,vtu", units = "input", stem, hemisphere = "both";
  std::vector<long long> steps;
  std::vector<double> times;
  bool quiet = false;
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
  const fs::path pvd = dir / (stem + ".pvd"), xdmf = dir / (stem + ".xdmf");
  if (want_vtu) outputs.push_back({pvd, "--out", ""});
  if (want_xdmf) outputs.push_back({xdmf, "--out", ""});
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

  std::vector<std::pair<double, fs::path>> series;
  std::size_t nfiles = 0;
  for (std::int64_t s : steps) {
    const h5::SnapshotRecord snap = h5::read_snapshot(f, s, false);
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
  }
  if (want_vtu) {
    write_pvd(pvd, series);
    ++nfiles;
  }
  if (want_xdmf) {
    const h5::ResultXdmf view = h5::result_xdmf(f);
    write_xdmf(xdmf, a.file, view.entities, view.comment);
    ++nfiles;
  }
  if (!a.quiet) {
    std::string names;
    for (ExportFormat fm : formats) names += (names.empty() ? "" : ",") + std::string(export_format_name(fm));
    const std::string units =
        input_units ? (frame.units == "unknown" ? std::string("the input's units (unknown unit) and frame of ")
                                                : "the input's " + frame.units + " and frame of ") +
                          frame.file
                    : std::string("normalised units");
    fmt::print("exported {} snapshot(s) of {} to {}: {} files ({}) in {}{}\n", steps.size(), a.file, dir.string(),
               nfiles, names, units,
               want_xdmf && input_units ? "; the .xdmf references the HDF5 datasets, in normalised units" : "");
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
  sub->callback([args] {
    args->quiet = !log::show_info();  // -q/--quiet, CORTEXFOLD_LOG_LEVEL (host/core/log.hpp)
    run_export(*args);
  });
}

}  // namespace cf::cli
