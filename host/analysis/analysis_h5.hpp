#pragma once
// The analysis results as the records of their HDF5 layouts (host/output/surface_analysis.hpp,
// host/output/comparison.hpp; docs/hdf5-schema.md §3, §6): `cortexfold analyze` writes one
// per snapshot (/analysis/<step>), `cortexfold compare --out` the comparison file.
#include <cstdint>
#include <string>

#include "host/analysis/compare.hpp"
#include "host/output/comparison.hpp"
#include "host/output/surface_analysis.hpp"

namespace cf::analysis {

/// The record of surface s's analysis r; T: the smoothing time used (length^2).
h5::SurfaceAnalysisRecord surface_analysis_record(const SurfaceMesh& s, const SurfaceAnalysis& r,
                                                  const CompareOptions& opt, double T);

/// The record of a comparison of A and B (command_line, omp_threads: provenance).
h5::ComparisonRecord comparison_record(const SurfaceMesh& A, const SurfaceMesh& B, const CompareResult& r,
                                       const CompareOptions& opt, const std::string& command_line,
                                       std::int64_t omp_threads);

}  // namespace cf::analysis
