#pragma once
// HDF5 layout of one surface's analysis (docs/hdf5-schema.md §3), shared by
// `cortexfold compare --out` (groups /A and /B) and `cortexfold analyze` (/analysis/<step>).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "host/analysis/compare.hpp"
#include "host/output/h5file.hpp"

namespace cf::analysis {

std::vector<double> to_vec(const Eigen::VectorXd& v);
/// Row-major copy of a column-major Eigen matrix (#rows x #cols as stored in HDF5).
std::vector<double> to_rowmajor(const Eigen::MatrixXd& m);

/// Writes group g: attrs (source, status, area, volume, hull_area, gyrification_index, ...),
/// textures/{A1, A1_curv, A2, <texture>_smoothed}, eigen/{values, vectors}, sphere/{...}.
/// T: the smoothing time used (length^2).
void write_surface_analysis(h5::File& f, const std::string& g, const SurfaceMesh& s, const SurfaceAnalysis& r,
                            const CompareOptions& opt, double T);

}  // namespace cf::analysis
