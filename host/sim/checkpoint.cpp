#include "host/sim/checkpoint.hpp"

#include <fmt/format.h>

#include "host/core/error.hpp"
#include "host/output/h5file.hpp"
#include "host/sim/sim_config.hpp"

namespace cf {

void write_checkpoint(const std::filesystem::path& path, const Simulation& sim) {
  auto f = h5::File::create(path);
  write_checkpoint_group(f, sim);
  f.commit();
}

void write_checkpoint_group(h5::File& f, const Simulation& sim) {
  const auto& s = sim.solver();
  const hsize_t n = static_cast<hsize_t>(s.num_nodes());
  f.create_group("/checkpoint");
  f.write("/checkpoint/x", s.x(), {n, 3});
  f.write("/checkpoint/v", s.v(), {n, 3});
  f.set_attr("/checkpoint", "t", s.time());
  f.set_attr("/checkpoint", "step", static_cast<std::int64_t>(s.step_count()));
  f.set_attr("/checkpoint", "dt", s.dt());
  f.set_attr("/checkpoint", "num_nodes", static_cast<std::int64_t>(s.num_nodes()));
  f.set_attr("/checkpoint", "num_tets", static_cast<std::int64_t>(s.num_tets()));
  f.set_attr("/checkpoint", "config_json", sim_config_to_json(sim.config()));
}

void read_checkpoint(const std::filesystem::path& path, Simulation& sim) {
  auto f = h5::File::open_read(path);
  read_checkpoint_group(f, sim);
}

void read_checkpoint_group(const h5::File& f, Simulation& sim) {
  const std::string where_ = f.path().string();
  if (!f.exists("/checkpoint"))
    throw DataError("not-a-checkpoint", where_ + ": no /checkpoint group; pass a file written by --checkpoint");
  auto& s = sim.solver();
  const auto nn = f.attr_int("/checkpoint", "num_nodes"), nt = f.attr_int("/checkpoint", "num_tets");
  if (nn != s.num_nodes() || nt != s.num_tets())
    throw DataError("checkpoint-mismatch",
                    fmt::format("{}: checkpoint of a mesh with {} nodes / {} tets, this mesh has {} / {}; resume with "
                                "the mesh the run started from",
                                where_, nn, nt, s.num_nodes(), s.num_tets()));
  const double dt = f.attr_double("/checkpoint", "dt");
  if (dt != s.dt())
    throw DataError("checkpoint-mismatch", fmt::format("{}: checkpoint dt = {} but this configuration gives dt = {}; "
                                                       "resume with the run's configuration",
                                                       where_, dt, s.dt()));
  std::vector<hsize_t> dx, dv;
  auto x = f.read_double("/checkpoint/x", &dx);
  auto v = f.read_double("/checkpoint/v", &dv);
  if (x.size() != 3 * static_cast<size_t>(nn) || v.size() != x.size())
    throw DataError("checkpoint-mismatch", where_ + ": /checkpoint/x or /checkpoint/v has the wrong shape");
  s.set_state(x, v, f.attr_double("/checkpoint", "t"), f.attr_int("/checkpoint", "step"));
}

}  // namespace cf
