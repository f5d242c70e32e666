#pragma once
// One nanoflann k-d tree over the rows of a row-major #n x 3 matrix (MatX3r), for every
// closest-point query of the host layer: surface vertices and face centroids (simulation.cpp's
// depth and csn), map vertices (growth_maps.cpp), mesh points (descriptors.cpp) and sphere-map
// centroids (resample.cpp). The tree indexes rows; it does not copy them, so the matrix must
// outlive it and stay unchanged.
#include <cstddef>
#include <nanoflann.hpp>

#include "host/mesh/tet_mesh.hpp"

namespace cf {

/// nanoflann dataset adaptor: row i of *rows is point i.
struct RowCloud {
  const MatX3r* rows = nullptr;
  size_t kdtree_get_point_count() const { return static_cast<size_t>(rows->rows()); }
  real_t kdtree_get_pt(size_t i, size_t d) const {
    return (*rows)(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(d));
  }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;  // nanoflann computes the bounding box itself
  }
};

/// The L2 tree over a RowCloud; `Index` is the type of the row indices the searches return.
template <class Index>
using RowKdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<real_t, RowCloud>, RowCloud, 3, Index>;

}  // namespace cf
