#include "host/analysis/nodal_domains.hpp"

namespace cf::analysis {

NodalDomains nodal_domains(const VertexAdjacency& adj, const Eigen::Ref<const Eigen::VectorXd>& u, index_t small_size) {
  const index_t nv = static_cast<index_t>(u.size());
  NodalDomains nd;
  nd.label.assign(static_cast<size_t>(nv), -1);
  std::vector<index_t> stack;
  auto sign = [&](index_t v) { return u[v] > 0 ? 1 : (u[v] < 0 ? -1 : 0); };
  for (index_t v = 0; v < nv; ++v) {
    const int sv = sign(v);
    if (sv == 0) {
      ++nd.zero_vertices;
      continue;
    }
    if (nd.label[v] >= 0) continue;
    // Breadth over same-sign neighbours (iterative, deterministic seed order).
    const index_t id = nd.count++;
    (sv > 0 ? nd.positive : nd.negative)++;
    index_t members = 0;
    stack.assign(1, v);
    nd.label[v] = id;
    while (!stack.empty()) {
      const index_t x = stack.back();
      stack.pop_back();
      ++members;
      for (index_t k = adj.offset[x]; k < adj.offset[x + 1]; ++k) {
        const index_t y = adj.nbr[k];
        if (nd.label[y] < 0 && sign(y) == sv) {
          nd.label[y] = id;
          stack.push_back(y);
        }
      }
    }
    nd.size.push_back(members);
    if (members <= small_size) ++nd.small_domains;
  }
  return nd;
}

}  // namespace cf::analysis
