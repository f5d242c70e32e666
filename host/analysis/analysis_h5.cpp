#include "host/analysis/analysis_h5.hpp"

namespace cf::analysis {

h5::SurfaceAnalysisRecord surface_analysis_record(const SurfaceMesh& s, const SurfaceAnalysis& r,
                                                  const CompareOptions& opt, double T) {
  h5::SurfaceAnalysisRecord o;
  o.source = s.source;
  o.status = r.status;
  o.area = r.shape.area;
  o.volume = r.shape.volume;
  o.hull_area = r.shape.hull_area;
  o.gyrification_index = r.shape.gyrification_index;
  o.degenerate_triangles = static_cast<std::int64_t>(r.check.degenerate_faces);
  o.clamped_triangles = static_cast<std::int64_t>(r.clamped_faces);
  o.a1 = r.a1;
  o.a1_curv = r.a1_curvature;
  o.a2 = r.a2;
  o.texture = to_string(opt.texture);
  o.texture_smoothed = r.texture;
  o.sd = r.sulcal_depth;
  o.si = r.shape_index;
  o.cv = r.curvedness;
  o.has_wavelength = true;
  o.wavelength_status = r.wavelength.status;
  o.wavelength_degree = r.wavelength.degree;
  o.wavelength_l_min = r.wavelength.l_min;
  o.wavelength_l_max = r.wavelength.l_max;
  o.wavelength_radius = r.wavelength.radius;
  o.wavelength = r.wavelength.wavelength;
  o.wavelength_band_rms = r.wavelength.band_rms;
  o.wavelength_power = r.wavelength.power;
  o.smooth_time = T;
  o.smooth_steps = static_cast<std::int64_t>(opt.smooth_steps);
  o.eigenvalues = r.eig.values;
  o.eigenvectors = r.eig.vectors;
  o.mass = to_string(opt.mass);
  o.shift = opt.eigen.sigma;
  o.tol = opt.eigen.tol;
  o.n_requested = static_cast<std::int64_t>(opt.eigen.num_pairs);
  o.backend = r.eig.backend;
  o.max_residual = r.eig.max_residual;
  o.orthonormality_error = r.eig.orthonormality_error;
  o.lambda0_ratio = r.eig.lambda0_ratio;
  o.nodal_domains.assign(r.selection.nodal_count.begin(), r.selection.nodal_count.end());
  for (int d = 0; d < 3; ++d) {
    o.selected[static_cast<std::size_t>(d)] = r.selection.index[static_cast<std::size_t>(d)];
    o.signs[static_cast<std::size_t>(d)] = r.selection.sign[static_cast<std::size_t>(d)];
    o.corr[static_cast<std::size_t>(d)] = r.selection.corr[static_cast<std::size_t>(d)];
  }
  o.sphere = r.sphere;
  o.sphere_status = r.selection.status;
  o.flipped = static_cast<std::int64_t>(r.quality.flipped);
  o.flipped_area_fraction = r.quality.flipped_area_fraction;
  o.degree = r.quality.degree;
  o.min_spherical_area = r.quality.min_spherical_area;
  o.max_spherical_area = r.quality.max_spherical_area;
  o.gate_passed = r.gate_passed;
  return o;
}

h5::ComparisonRecord comparison_record(const SurfaceMesh& A, const SurfaceMesh& B, const CompareResult& r,
                                       const CompareOptions& opt, const std::string& command_line,
                                       std::int64_t omp_threads) {
  h5::ComparisonRecord o;
  o.command_line = command_line;
  o.omp_threads = omp_threads;
  o.a = surface_analysis_record(A, r.a, opt, r.smooth_time);
  o.b = surface_analysis_record(B, r.b, opt, r.smooth_time);
  o.plain_ab = r.r_ab.r;
  o.area_ab = r.r_ab_weighted.r;
  o.plain_ba = r.r_ba.r;
  o.area_ba = r.r_ba_weighted.r;
  o.texture = to_string(opt.texture);
  o.smooth_time = r.smooth_time;
  o.status = r.status;
  if (r.a_on_b.size() > 0) {
    o.a_on_b = r.a_on_b;
    o.b_on_a = r.b_on_a;
    o.fallbacks_ab = static_cast<std::int64_t>(r.stats_ab.fallbacks());
    o.fallbacks_ba = static_cast<std::int64_t>(r.stats_ba.fallbacks());
  }
  return o;
}

}  // namespace cf::analysis
