#pragma once
// The XDMF view of a result in the input file's units and frame (`<out>.physical.xdmf`, written
// by simulate, by a study for each member and by `export --format xdmf`): the same entities as
// write_xdmf (host/io/xdmf.hpp), every geometry mapped by x = c + s R x' (host/mesh/normalize.hpp)
// while still referencing the stored datasets (nothing copied).
//
// Layout: an XDMF 2 file (Version="2.0") whose Geometry is X_Y_Z, coordinate k a Function
// DataItem "$0+$1*$2[+$3*$4...]" = c_k + sum_j (s R_kj) x'_j over HyperSlab columns j of the
// stored positions (zero coefficients left out), the constants as XML DataItems at 17 digits
// (exact). Read by ParaView's "XDMF Reader" (Xdmf 2; ParaView 5.11's Xdmf3 readers leave a
// Function geometry empty) and VisIt. Each Function opens with an XML comment naming its
// dataset: the Xdmf 2 reader caches a grid's geometry under the text of its first DataItem's
// first child, so every step gets its own key. Topology and attributes as write_xdmf.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "host/io/xdmf.hpp"
#include "host/mesh/normalize.hpp"

namespace cf {

/// x = c + s R x': the map from the stored (normalised) positions to the input's.
struct XdmfInputFrame {
  std::array<double, 3> center{0, 0, 0};                      ///< c
  double scale = 1;                                           ///< s
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};  ///< R, row-major
};

/// (c, s, R) of a Normalization.
XdmfInputFrame xdmf_input_frame(const Normalization& norm);

/// "<h5 path without extension>.physical.xdmf".
std::filesystem::path input_frame_xdmf_path(const std::filesystem::path& h5_path);

/// Writes the input-frame view (layout above) atomically. std::invalid_argument when a
/// geometry is not #points x 3, else as write_xdmf.
void write_xdmf_input_frame(const std::filesystem::path& xdmf_path, const std::filesystem::path& h5_path,
                            const std::vector<XdmfEntity>& entities, const std::string& comment,
                            const XdmfInputFrame& frame);

/// Both sidecars of a result `h5_path`: "<h5 without extension>.xdmf" (write_xdmf, normalised)
/// and input_frame_xdmf_path(h5_path) (`norm`; its comment names `units` and `input_file`).
/// `entities`/`comment`: h5::result_xdmf of the file.
void write_result_sidecars(const std::filesystem::path& h5_path, const std::vector<XdmfEntity>& entities,
                           const std::string& comment, const Normalization& norm, const std::string& units,
                           const std::string& input_file);

}  // namespace cf
