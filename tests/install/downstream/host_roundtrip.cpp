// The installed host libraries: a regular tetrahedron written as a Netgen mesh and read back
// (cortexfold::io, load_tet_mesh validates it), its quality (cortexfold::mesh: min dihedral
// acos(1/3) = 70.5288 deg, radius ratio 1), and an HDF5 file written and read (cortexfold::output).
// Usage: host_roundtrip WORKDIR. Exit 0 on success.
#include <cmath>
#include <cstdio>
#include <string>

#include "cortexfold/version.hpp"
#include "host/io/mesh_io.hpp"
#include "host/mesh/quality.hpp"
#include "host/output/h5file.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: host_roundtrip WORKDIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  try {
    cf::TetMesh t;
    t.nodes.resize(4, 3);
    t.nodes << 1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1;
    t.tets.resize(1, 4);
    t.tets << 0, 1, 2, 3;
    if (cf::signed_tet_volume(t.nodes.row(0).transpose(), t.nodes.row(1).transpose(), t.nodes.row(2).transpose(),
                              t.nodes.row(3).transpose()) < 0)
      std::swap(t.tets(0, 2), t.tets(0, 3));
    t.tet_domain = {1};
    t.reset_input_ids();
    cf::write_tet_mesh(t, dir + "/regular.mesh");
    const cf::TetMesh back = cf::load_tet_mesh(dir + "/regular.mesh");
    const cf::MeshQuality q = cf::compute_mesh_quality(back);
    const double want = std::acos(1.0 / 3.0) * 180.0 / M_PI;
    std::printf("cortexfold %s: %d tet, min dihedral %.6f deg, radius ratio %.6f\n", cf::kVersion,
                static_cast<int>(q.num_tets), q.min_dihedral_deg, q.min_radius_ratio);
    if (q.num_tets != 1 || std::abs(q.min_dihedral_deg - want) > 1e-9 || std::abs(q.min_radius_ratio - 1.0) > 1e-12) {
      std::fprintf(stderr, "host_roundtrip: quality of the regular tet is wrong\n");
      return 1;
    }
    {
      cf::h5::File f = cf::h5::File::create(dir + "/roundtrip.h5");
      f.write_string("/greeting", "hello from a downstream project");
      f.commit();
    }
    const std::string s = cf::h5::File::open_read(dir + "/roundtrip.h5").read_string("/greeting");
    if (s != "hello from a downstream project") {
      std::fprintf(stderr, "host_roundtrip: HDF5 string read back as '%s'\n", s.c_str());
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "host_roundtrip: %s\n", e.what());
    return 1;
  }
  return 0;
}
