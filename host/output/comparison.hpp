#pragma once
// The comparison file (`cortexfold compare A B --out cmp.h5`, docs/hdf5-schema.md §6):
//   root attributes    provenance (schema.hpp), status (string, = /correlation status)
//   /A, /B             the analysis of each surface (surface_analysis.hpp)
//   /correlation       attributes plain_ab, area_ab, plain_ba, area_ba, T (float64),
//                      texture, status (strings); when the maps exist also fallbacks_ab,
//                      fallbacks_ba (int64) and the datasets a_on_b [#V_B], b_on_a [#V_A]
//                      (float64: each texture resampled onto the other surface)
#include <cstdint>
#include <string>

#include "host/output/h5file.hpp"
#include "host/output/surface_analysis.hpp"

namespace cf::h5 {

struct ComparisonRecord {
  std::string command_line;          ///< root attribute command_line (provenance)
  std::int64_t omp_threads = 0;      ///< root attribute omp_threads (provenance)
  SurfaceAnalysisRecord a, b;        ///< /A, /B
  double plain_ab = 0, area_ab = 0;  ///< Pearson r of A's texture on B vs B's (plain, area-weighted)
  double plain_ba = 0, area_ba = 0;  ///< the other direction
  std::string texture;               ///< texture compared: A1, A1curv or A2
  double smooth_time = 0;            ///< T, length^2
  std::string status;                ///< "OK" or the first problem, e.g. "NODAL(A)"
  Eigen::VectorXd a_on_b, b_on_a;    ///< empty: not stored (no maps); then no fallbacks either
  std::int64_t fallbacks_ab = 0, fallbacks_ba = 0;
};

void write_comparison(File& f, const ComparisonRecord& r);
ComparisonRecord read_comparison(const File& f);

}  // namespace cf::h5
