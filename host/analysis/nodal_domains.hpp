#pragma once
// Nodal domains of a P1 function u (#V) on a surface, by the strict rule: the connected
// components of the subgraph of vertices with u > 0, plus those of the subgraph with u < 0;
// vertices with u == 0 belong to no domain. (Exact for P1 functions: a lenient rule that
// attaches zeros to both signs merges domains that touch at a zero vertex, e.g. it finds 2
// instead of 4 for xy on a sphere.) Courant: u_1 has exactly 2 on a closed connected surface.
#include <Eigen/Core>
#include <vector>

#include "host/analysis/topology.hpp"

namespace cf::analysis {

struct NodalDomains {
  index_t count = 0;           ///< positive + negative domains
  index_t positive = 0;        ///< domains with u > 0
  index_t negative = 0;        ///< domains with u < 0
  index_t zero_vertices = 0;   ///< vertices with u == 0 (in no domain)
  index_t small_domains = 0;   ///< domains with <= small_size vertices (flagged: often noise)
  std::vector<index_t> label;  ///< #V domain id 0..count-1, -1 for zero vertices
  std::vector<index_t> size;   ///< count: vertices per domain
};

/// adj: vertex_adjacency of the surface; u: #V values.
NodalDomains nodal_domains(const VertexAdjacency& adj, const Eigen::Ref<const Eigen::VectorXd>& u,
                           index_t small_size = 3);

}  // namespace cf::analysis
