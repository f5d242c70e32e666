#include "host/output/checkpoint.hpp"

#include "host/core/error.hpp"

namespace cf::h5 {

void write_checkpoint_state(File& f, const CheckpointState& s, const std::vector<double>& x,
                            const std::vector<double>& v) {
  const auto n = static_cast<hsize_t>(s.num_nodes);
  f.create_group("/checkpoint");
  f.write("/checkpoint/x", x, {n, 3});
  f.write("/checkpoint/v", v, {n, 3});
  f.set_attr("/checkpoint", "t", s.t);
  f.set_attr("/checkpoint", "step", s.step);
  f.set_attr("/checkpoint", "dt", s.dt);
  f.set_attr("/checkpoint", "num_nodes", s.num_nodes);
  f.set_attr("/checkpoint", "num_tets", s.num_tets);
  f.set_attr("/checkpoint", "config_json", s.config_json);
}

void write_checkpoint(File& f, const CheckpointState& s, const std::vector<double>& x, const std::vector<double>& v,
                      const PerturbationRecord& perturbation, std::int64_t total_steps,
                      const std::vector<SnapshotRecord>& snapshots) {
  write_checkpoint_state(f, s, x, v);
  write_perturbation(f, perturbation);
  f.set_attr("/checkpoint", "total_steps", total_steps);
  for (const auto& snap : snapshots) write_snapshot(f, snap);
  if (s.identity) write_run_identity(f, *s.identity);
}

CheckpointRecord read_checkpoint_state(const File& f) {
  if (!f.exists("/checkpoint"))
    throw DataError("not-a-checkpoint",
                    f.path().string() + ": no /checkpoint group; pass a file written by --checkpoint");
  CheckpointRecord r;
  CheckpointState& s = r.state;
  s.num_nodes = f.attr_int("/checkpoint", "num_nodes");
  s.num_tets = f.attr_int("/checkpoint", "num_tets");
  s.dt = f.attr_double("/checkpoint", "dt");
  s.t = f.attr_double("/checkpoint", "t");
  s.step = f.attr_int("/checkpoint", "step");
  s.config_json = f.attr_string("/checkpoint", "config_json");
  std::vector<hsize_t> dx, dv;
  r.x = f.read_double("/checkpoint/x", &dx);
  r.v = f.read_double("/checkpoint/v", &dv);
  const std::vector<hsize_t> want = {static_cast<hsize_t>(s.num_nodes), 3};
  if (r.x.size() != 3 * static_cast<std::size_t>(s.num_nodes) || r.v.size() != r.x.size() || dx != want || dv != want)
    throw DataError("checkpoint-mismatch", f.path().string() + ": /checkpoint/x or /checkpoint/v has the wrong shape");
  if (f.has_attr("/checkpoint", "total_steps")) r.total_steps = f.attr_int("/checkpoint", "total_steps");
  s.identity = read_run_identity(f);
  return r;
}

CheckpointRecord read_checkpoint(const File& f) {
  CheckpointRecord r = read_checkpoint_state(f);
  if (has_perturbation(f)) r.perturbation = read_perturbation(f);
  for (std::int64_t step : list_snapshots(f)) r.snapshots.push_back(read_snapshot(f, step, true));
  return r;
}

}  // namespace cf::h5
