#pragma once
// Regional growth and thickness maps (config keys growth.alpha_map, growth.H_map,
// growth.no_growth_mask; docs/configuration.md [growth]).
//
// A map is one value per vertex of the mesh's boundary surface: a multiplier of alpha(t)
// (alpha_map, values >= 0) or of H(t) (H_map, values > 0). Files:
//   *.gii                     GIFTI with exactly one per-vertex data array (.func.gii,
//                             .shape.gii, .label.gii: Dimensionality 1, Dim0 = #V)
//   FreeSurfer morph file     lh.thickness, lh.curv, lh.sulc, ... (binary, any name; new or old
//                             format, recognised by its content)
//   label file + table        either of the above holding integer labels (a .label.gii, or
//                             any file of integer values) with growth.alpha_map_labels /
//                             growth.H_map_labels = { 1 = 2.0, 2 = 0.5 }: the multiplier of
//                             each label; every label the file holds must be in the table
// The mask (growth.no_growth_mask, alpha multiplier set to 0 after smoothing) is a FreeSurfer
// ASCII label (*.label: the listed vertex numbers are masked) or a per-vertex file as above:
// masked where the value is >= growth.no_growth_mask_threshold [0.5], or, when
// growth.no_growth_mask_labels = [..] is given, where the (integer) value is one of them.
//
// Vertex order (growth.map_vertex_order):
//   "input"  [default] vertex k of the map = the k-th boundary node of the mesh in increasing
//            node number of the mesh FILE (before cortexfold's locality reordering). For a mesh
//            made by `cortexfold mesh from-surface` without --size (the surface kept as it is)
//            this is the input surface's own vertex order, so its FreeSurfer/GIFTI maps apply
//            directly.
//   "result" vertex k = row k of /mesh/surface/nodes of a result file, the order of every
//            surface `cortexfold export` writes (e.g. the t = 0 snapshot), for maps made on
//            an exported surface.
// Either way the map must have exactly as many values as the mesh has boundary vertices.
//
// Into the volume: node i takes the (smoothed, masked) value of its closest surface vertex
// csn_i (model.md §3); a tet's multiplier is the mean over its 4 nodes (as ybar, grbar).
// Smoothing (growth.map_smoothing_radius r, normalised units, 0 = none): value at vertex v =
// sum_u w_u m_u / sum_u w_u over the surface vertices u within EUCLIDEAN distance r of v on the
// reference (t = 0) surface, w_u = exp(-d^2 / (2 sigma^2)), sigma = r / 2. Euclidean, not
// geodesic: across a narrow sulcus the two banks mix; keep r below the banks' distance.
// A uniform map of 1 gives multipliers of exactly 1 (numerator and denominator are the same
// sums), so its run is bitwise the run without a map.
#include <map>
#include <string>
#include <vector>

#include "host/mesh/surface_mesh.hpp"
#include "host/mesh/tet_mesh.hpp"
#include "kernels/types.hpp"

namespace cf {

/// One per-vertex map file.
struct GrowthMapSource {
  std::string path;                    ///< "" = no map (resolved against the config file's folder)
  std::map<long long, double> labels;  ///< non-empty: the file holds integer labels -> multipliers
  bool set() const { return !path.empty(); }
};

enum class MapVertexOrder { Input, Result };
/// "input", "result".
const char* map_vertex_order_name(MapVertexOrder o);
bool parse_map_vertex_order(const std::string& s, MapVertexOrder* out);

struct GrowthMapsConfig {
  GrowthMapSource alpha;                         ///< growth.alpha_map (+ alpha_map_labels)
  GrowthMapSource H;                             ///< growth.H_map (+ H_map_labels)
  std::string mask;                              ///< growth.no_growth_mask ("" = none)
  std::vector<long long> mask_labels;            ///< growth.no_growth_mask_labels
  double mask_threshold = 0.5;                   ///< growth.no_growth_mask_threshold
  double smoothing_radius = 0.0;                 ///< growth.map_smoothing_radius (normalised units)
  MapVertexOrder order = MapVertexOrder::Input;  ///< growth.map_vertex_order
  bool any() const { return alpha.set() || H.set() || !mask.empty(); }
};

/// Per-node multipliers for the solver (SolverMesh::alpha_scale / H_scale), empty where no
/// map applies, and what was read (for the log).
struct NodeGrowthMaps {
  std::vector<real_t> alpha_scale;  ///< #N or empty
  std::vector<real_t> H_scale;      ///< #N or empty
  index_t masked_vertices = 0;      ///< surface vertices set to alpha multiplier 0 by the mask
  double alpha_min = 1, alpha_max = 1, H_min = 1, H_max = 1;  ///< over surface vertices, after smoothing
};

/// Per-vertex values of a map file (GIFTI with one array, or FreeSurfer morph); DataError
/// naming the file when it holds none or several arrays, or is of another kind.
std::vector<double> read_vertex_values(const std::string& path);

/// A FreeSurfer ASCII label file's vertex numbers (0-based, as listed); DataError naming the
/// file and line on a malformed file.
std::vector<long long> read_freesurfer_label_vertices(const std::string& path);

/// Permutation from the mesh's surface vertices (TetSurface order) to map vertices:
/// map_index[s] for surface vertex s under `order` (Result: s; Input: rank of the node's
/// input id among the boundary nodes).
std::vector<index_t> map_index_of_surface_vertices(const TetMesh& mesh, const TetSurface& surf, MapVertexOrder order);

/// The per-surface-vertex multiplier of one map (TetSurface order), checked: count equal to
/// the surface's vertex count, every value finite and >= min_value (> when !allow_equal), label
/// values integers listed in the table. `key` names the config key in messages.
std::vector<double> load_surface_map(const GrowthMapSource& src, const std::string& key,
                                     const std::vector<index_t>& map_index, const std::string& mesh_name,
                                     bool zero_allowed);

/// Gaussian smoothing over Euclidean neighbourhoods of the surface (see the header comment);
/// radius <= 0 returns the values unchanged.
std::vector<double> smooth_surface_values(const MatX3r& V, const std::vector<double>& values, double radius);

/// Reads, checks, smooths and masks the maps of `cfg` on the surface `surf` of `mesh` (the
/// run's reference mesh) and carries them to the nodes through csn (#N closest surface vertex).
NodeGrowthMaps build_node_growth_maps(const GrowthMapsConfig& cfg, const TetMesh& mesh, const TetSurface& surf,
                                      const std::vector<SurfVertId>& csn);

}  // namespace cf
