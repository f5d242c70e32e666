#include "host/analysis/analysis_h5.hpp"

namespace cf::analysis {

std::vector<double> to_vec(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

std::vector<double> to_rowmajor(const Eigen::MatrixXd& m) {
  std::vector<double> r(static_cast<size_t>(m.size()));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) r[static_cast<size_t>(i * m.cols() + j)] = m(i, j);
  return r;
}

void write_surface_analysis(h5::File& f, const std::string& g, const SurfaceMesh& s, const SurfaceAnalysis& r,
                            const CompareOptions& opt, double T) {
  const hsize_t nv = static_cast<hsize_t>(s.V.rows());
  f.create_group(g);
  f.set_attr(g, "source", s.source);
  f.set_attr(g, "status", r.status);
  f.set_attr(g, "area", r.shape.area);
  f.set_attr(g, "volume", r.shape.volume);
  f.set_attr(g, "hull_area", r.shape.hull_area);
  f.set_attr(g, "gyrification_index", r.shape.gyrification_index);
  f.set_attr(g, "degenerate_triangles", static_cast<std::int64_t>(r.check.degenerate_faces));
  f.set_attr(g, "clamped_triangles", static_cast<std::int64_t>(r.clamped_faces));
  f.write(g + "/textures/A1", to_vec(r.a1), {nv});
  f.write(g + "/textures/A1_curv", to_vec(r.a1_curvature), {nv});
  f.write(g + "/textures/A2", to_vec(r.a2), {nv});
  const std::string sm = g + "/textures/" + to_string(opt.texture) + "_smoothed";
  f.write(sm, to_vec(r.texture), {nv});
  f.set_attr(sm, "T", T);
  f.set_attr(sm, "steps", static_cast<std::int64_t>(opt.smooth_steps));
  const hsize_t k = static_cast<hsize_t>(r.eig.values.size());
  f.write(g + "/eigen/values", to_vec(r.eig.values), {k});
  f.write(g + "/eigen/vectors", to_rowmajor(r.eig.vectors), {nv, k});
  f.set_attr(g + "/eigen", "mass", to_string(opt.mass));
  f.set_attr(g + "/eigen", "shift", opt.eigen.sigma);
  f.set_attr(g + "/eigen", "tol", opt.eigen.tol);
  f.set_attr(g + "/eigen", "n_requested", static_cast<std::int64_t>(opt.eigen.num_pairs));
  f.set_attr(g + "/eigen", "backend", r.eig.backend);
  f.set_attr(g + "/eigen", "max_residual", r.eig.max_residual);
  f.set_attr(g + "/eigen", "orthonormality_error", r.eig.orthonormality_error);
  f.set_attr(g + "/eigen", "lambda0_ratio", r.eig.lambda0_ratio);
  std::vector<std::int32_t> nodal(r.selection.nodal_count.begin(), r.selection.nodal_count.end());
  f.write(g + "/sphere/nodal_domains", nodal, {static_cast<hsize_t>(nodal.size())});
  f.write(g + "/sphere/selected", std::vector<std::int32_t>(r.selection.index.begin(), r.selection.index.end()), {3});
  f.write(g + "/sphere/signs", std::vector<std::int32_t>(r.selection.sign.begin(), r.selection.sign.end()), {3});
  f.write(g + "/sphere/corr", std::vector<double>(r.selection.corr.begin(), r.selection.corr.end()), {3});
  if (r.sphere.rows() > 0)
    f.write(g + "/sphere/coords", std::vector<double>(r.sphere.data(), r.sphere.data() + r.sphere.size()), {nv, 3});
  f.set_attr(g + "/sphere", "status", r.selection.status);
  f.set_attr(g + "/sphere", "flipped", static_cast<std::int64_t>(r.quality.flipped));
  f.set_attr(g + "/sphere", "flipped_area_fraction", r.quality.flipped_area_fraction);
  f.set_attr(g + "/sphere", "degree", r.quality.degree);
  f.set_attr(g + "/sphere", "min_spherical_area", r.quality.min_spherical_area);
  f.set_attr(g + "/sphere", "max_spherical_area", r.quality.max_spherical_area);
  f.set_attr(g + "/sphere", "gate_passed", static_cast<std::int64_t>(r.gate_passed));
}

}  // namespace cf::analysis
