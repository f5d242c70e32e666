#pragma once
// XDMF 3 writer: a light XML description of heavy data that stays in an HDF5 file (nothing is
// copied). host/output describes what a result holds (h5::result_xdmf, schema.hpp); this
// writes it. Layout written, the one ParaView's Xdmf3 readers (5.11: Xdmf3ReaderS/T) show as
// one multiblock whose blocks keep their names across time steps:
//   <Domain>
//     <Grid Name="<entity>" GridType="Collection" CollectionType="Temporal">  one per entity
//       <Grid Name="<entity>" GridType="Uniform"> <Time Value="t"/> topology, geometry,
//         attributes </Grid>                                                   one per step
// An entity ("surface", "volume") keeps its name at every step, so a block's colouring and
// selection survive the time slider. Every step of an entity repeats its topology and geometry
// DataItems (the topology references one dataset; the geometry that step's positions).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace cf {

/// A dataset of the HDF5 file: its absolute path inside the file, shape, and element type
/// (integer: int32; else float64).
struct XdmfData {
  std::string dataset;
  std::vector<unsigned long long> dims;
  bool integer = false;
};

struct XdmfAttribute {
  std::string name;
  bool cell = false;  ///< Center="Cell" (else "Node")
  XdmfData data;      ///< [n] scalar or [n x 3] vector
};

/// One entity at one time step.
struct XdmfGrid {
  bool tetrahedra = false;  ///< Tetrahedron topology [n x 4], else Triangle [n x 3]
  XdmfData topology;
  XdmfData geometry;  ///< [#points x 3] XYZ
  std::vector<XdmfAttribute> attributes;
};

/// The time series of one entity.
struct XdmfEntity {
  std::string name;             ///< grid name at every step
  std::vector<double> times;    ///< model time of each step, increasing
  std::vector<XdmfGrid> steps;  ///< same length as times
};

/// Writes `xdmf_path` atomically. The HDF5 file is referenced relative to the XDMF file's
/// folder (absolute when they share no root), so the pair moves together. `comment` goes into
/// an XML comment at the top (units, source). std::invalid_argument when an entity's times
/// and steps differ in length or times do not increase; IoError when the file cannot be written.
void write_xdmf(const std::filesystem::path& xdmf_path, const std::filesystem::path& h5_path,
                const std::vector<XdmfEntity>& entities, const std::string& comment);

}  // namespace cf
