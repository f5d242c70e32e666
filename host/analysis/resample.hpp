#pragma once
// Resampling a texture from one spherical map onto points of another by central projection.
// Source: unit-sphere vertex positions S (#Vs x 3) with triangles F (#Fs x 3, counter-
// clockwise seen from outside) and values on its vertices. For each query q (a unit vector):
//   1. the k = 8 nearest normalised source-triangle centroids (nanoflann KD-tree);
//   2. for each, solve q = alpha a + beta b + gamma c (a, b, c the triangle's corners), weights
//      w = (alpha, beta, gamma) / (alpha + beta + gamma); accept the first triangle with
//      alpha + beta + gamma > 0 and all w >= -1e-12; value = w . (v_a, v_b, v_c);
//   3. fallback when none of the 8 contains q: walk across the edge opposite the most
//      negative weight (up to max_walk steps); else clamp the best candidate's weights to
//      >= 0 and renormalise. Both fallbacks are counted.
// Only maps that passed the quality gate (spherical_map.hpp) should be resampled.
#include <Eigen/Core>
#include <memory>

#include "host/mesh/surface_mesh.hpp"

namespace cf::analysis {

struct ResampleStats {
  index_t queries = 0;
  index_t direct = 0;   ///< found among the k nearest
  index_t walked = 0;   ///< found by walking across edges
  index_t clamped = 0;  ///< not found: clamped weights used
  index_t fallbacks() const { return walked + clamped; }
};

struct ResampleOptions {
  int k = 8;
  real_t weight_tol = 1e-12;
  int max_walk = 64;
};

class SphereResampler {
 public:
  /// S: #Vs x 3 unit vectors, F: #Fs x 3. Keeps references: S and F must outlive this object.
  SphereResampler(const MatX3r& S, const MatX3i& F, const ResampleOptions& opt = {});
  ~SphereResampler();
  SphereResampler(const SphereResampler&) = delete;
  SphereResampler& operator=(const SphereResampler&) = delete;

  /// Values (#Vs x m) at the query points Q (#Q x 3, need not be exactly unit). Returns #Q x m.
  Eigen::MatrixXd resample(const Eigen::MatrixXd& values, const MatX3r& Q, ResampleStats* stats = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-shot convenience for a single texture.
Eigen::VectorXd resample_on_sphere(const MatX3r& S_src, const MatX3i& F_src, const Eigen::VectorXd& values,
                                   const MatX3r& Q, ResampleStats* stats = nullptr, const ResampleOptions& opt = {});

}  // namespace cf::analysis
