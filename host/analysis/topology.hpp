#pragma once
// Combinatorial helpers shared by the analysis steps: unique edges, vertex adjacency (CSR) and
// face adjacency across edges. Pure index work on SurfaceMesh::F (#F x 3, 0-based).
#include <Eigen/Core>
#include <vector>

#include "host/mesh/surface_mesh.hpp"

namespace cf::analysis {

using MatX2i = Eigen::Matrix<index_t, Eigen::Dynamic, 2, Eigen::RowMajor>;

/// Undirected edges, each once, as (min, max) pairs sorted lexicographically.
///   returns #E x 2 (row-major), E[e] = (i, j) with i < j.
MatX2i unique_edges(const MatX3i& F);

/// Vertex-to-vertex adjacency in CSR form (neighbours of v are
/// nbr[offset[v]] .. nbr[offset[v+1]-1], sorted ascending, each once).
///   offset  #V + 1,  nbr  2 #E
struct VertexAdjacency {
  std::vector<index_t> offset;
  std::vector<index_t> nbr;
  index_t degree(index_t v) const { return offset[v + 1] - offset[v]; }
};
VertexAdjacency vertex_adjacency(index_t num_vertices, const MatX3i& F);

/// Face adjacency across edges of a closed oriented manifold:
///   returns #F x 3, row f, column c = the face sharing the edge opposite corner c of f
///   (edge F(f,(c+1)%3) -> F(f,(c+2)%3)), or -1 when that edge has no (unique) partner.
MatX3i face_adjacency(const MatX3i& F);

}  // namespace cf::analysis
