#include "host/output/result.hpp"

#include "host/core/error.hpp"

namespace cf::h5 {

void write_result(File& f, const ResultHeader& h, const TetMesh& mesh, const Normalization& norm,
                  const TetSurface& surface, const std::vector<SnapshotRecord>& snapshots) {
  write_provenance(f, h.command_line, static_cast<int>(h.omp_threads));
  write_config(f, h.config.toml, h.config.json);
  write_mesh_group(f, mesh, norm, &surface);
  write_input_frame(f, norm, mesh.source, h.input_units);
  write_perturbation(f, h.perturbation);
  f.set_attr("/", "total_steps", h.total_steps);
  for (const auto& s : snapshots) write_snapshot(f, s);
  if (h.identity) write_run_identity(f, *h.identity);
}

void write_input_frame(File& f, const Normalization& norm, const std::string& file, const std::string& units) {
  std::vector<double> R(9);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R[static_cast<std::size_t>(3 * i + j)] = norm.rotation(i, j);
  f.write("/mesh/normalization/rotation", R, {3, 3});
  f.set_attr("/mesh/normalization", "input_file", file);
  f.set_attr("/mesh/normalization", "input_units", units.empty() ? input_length_units(file) : units);
}

InputFrame read_input_frame(const File& f, Normalization* norm) {
  InputFrame fr;
  fr.file = f.has_attr("/mesh", "source") ? f.attr_string("/mesh", "source") : f.path().string();
  if (f.has_attr("/mesh/normalization", "input_file")) fr.file = f.attr_string("/mesh/normalization", "input_file");
  if (f.has_attr("/mesh/normalization", "input_units")) fr.units = f.attr_string("/mesh/normalization", "input_units");
  norm->rotation = Eigen::Matrix3d::Identity();
  if (f.exists("/mesh/normalization/rotation")) {
    std::vector<hsize_t> d;
    const std::vector<double> R = f.read_double("/mesh/normalization/rotation", &d);
    if (d.size() != 2 || d[0] != 3 || d[1] != 3)
      throw DataError("h5-schema", f.path().string() + ": dataset /mesh/normalization/rotation is not [3 x 3]");
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) norm->rotation(i, j) = R[static_cast<std::size_t>(3 * i + j)];
  }
  return fr;
}

std::int64_t read_total_steps(const File& f) { return f.attr_int("/", "total_steps"); }

ResultRecord read_result(const File& f, bool with_nodes) {
  ResultRecord r;
  r.provenance = read_provenance(f);
  r.header.command_line = r.provenance.command_line;
  r.header.omp_threads = r.provenance.omp_threads;
  r.header.config = read_config(f);
  r.mesh = read_mesh_group(f);
  r.frame = read_input_frame(f, &r.mesh.norm);
  r.surface = read_surface_group(f);
  r.header.perturbation = read_perturbation(f);
  r.header.total_steps = read_total_steps(f);
  r.header.identity = read_run_identity(f);
  for (std::int64_t s : list_snapshots(f)) r.snapshots.push_back(read_snapshot(f, s, with_nodes));
  return r;
}

void write_diagnostic_status(File& f, std::int64_t step, const std::string& status) {
  f.set_attr(snapshot_group_name(step), "diagnostic_status", status);
}

std::optional<std::string> read_diagnostic_status(const File& f, std::int64_t step) {
  const std::string g = snapshot_group_name(step);
  if (!f.has_attr(g, "diagnostic_status")) return std::nullopt;
  return f.attr_string(g, "diagnostic_status");
}

}  // namespace cf::h5
