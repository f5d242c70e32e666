#include "host/sim/checkpoint.hpp"

#include <fmt/format.h>

#include "host/core/error.hpp"
#include "host/output/checkpoint.hpp"
#include "host/output/h5file.hpp"
#include "host/sim/sim_config.hpp"

namespace cf {

h5::CheckpointState checkpoint_state(const Simulation& sim) {
  const auto& s = sim.solver();
  h5::CheckpointState c;
  c.t = s.time();
  c.step = static_cast<std::int64_t>(s.step_count());
  c.dt = s.dt();
  c.num_nodes = static_cast<std::int64_t>(s.num_nodes());
  c.num_tets = static_cast<std::int64_t>(s.num_tets());
  c.config_json = sim_config_to_json(sim.config());
  return c;
}

void write_checkpoint(const std::filesystem::path& path, const Simulation& sim) {
  auto f = h5::File::create(path);
  h5::write_checkpoint_state(f, checkpoint_state(sim), sim.solver().x(), sim.solver().v());
  f.commit();
}

void read_checkpoint(const std::filesystem::path& path, Simulation& sim) {
  auto f = h5::File::open_read(path);
  read_checkpoint_group(f, sim);
}

void read_checkpoint_group(const h5::File& f, Simulation& sim) {
  const std::string where_ = f.path().string();
  const h5::CheckpointRecord c = h5::read_checkpoint_state(f);
  auto& s = sim.solver();
  const auto nn = c.state.num_nodes, nt = c.state.num_tets;
  if (nn != s.num_nodes() || nt != s.num_tets())
    throw DataError("checkpoint-mismatch",
                    fmt::format("{}: checkpoint of a mesh with {} nodes / {} tets, this mesh has {} / {}; resume with "
                                "the mesh the run started from",
                                where_, nn, nt, s.num_nodes(), s.num_tets()));
  const double dt = c.state.dt;
  if (dt != s.dt())
    throw DataError("checkpoint-mismatch", fmt::format("{}: checkpoint dt = {} but this configuration gives dt = {}; "
                                                       "resume with the run's configuration",
                                                       where_, dt, s.dt()));
  s.set_state(c.x, c.v, c.state.t, c.state.step);
}

}  // namespace cf
