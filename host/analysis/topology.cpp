#include "host/analysis/topology.hpp"

#include <algorithm>
#include <cstdint>

namespace cf::analysis {

namespace {
inline std::uint64_t edge_key(index_t a, index_t b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}
}  // namespace

MatX2i unique_edges(const MatX3i& F) {
  std::vector<std::uint64_t> keys;
  keys.reserve(static_cast<size_t>(F.rows()) * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      index_t a = F(f, c), b = F(f, (c + 1) % 3);
      if (a == b) continue;
      keys.push_back(edge_key(std::min(a, b), std::max(a, b)));
    }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  MatX2i E(static_cast<Eigen::Index>(keys.size()), 2);
  for (size_t e = 0; e < keys.size(); ++e) {
    E(static_cast<Eigen::Index>(e), 0) = static_cast<index_t>(keys[e] >> 32);
    E(static_cast<Eigen::Index>(e), 1) = static_cast<index_t>(keys[e] & 0xffffffffu);
  }
  return E;
}

VertexAdjacency vertex_adjacency(index_t num_vertices, const MatX3i& F) {
  const MatX2i E = unique_edges(F);
  VertexAdjacency adj;
  adj.offset.assign(static_cast<size_t>(num_vertices) + 1, 0);
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    ++adj.offset[E(e, 0) + 1];
    ++adj.offset[E(e, 1) + 1];
  }
  for (index_t v = 0; v < num_vertices; ++v) adj.offset[v + 1] += adj.offset[v];
  adj.nbr.resize(adj.offset.back());
  std::vector<index_t> fill(adj.offset.begin(), adj.offset.end() - 1);
  // Each list is sorted afterwards so neighbour order never depends on edge order.
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    adj.nbr[fill[E(e, 0)]++] = E(e, 1);
    adj.nbr[fill[E(e, 1)]++] = E(e, 0);
  }
  for (index_t v = 0; v < num_vertices; ++v)
    std::sort(adj.nbr.begin() + adj.offset[v], adj.nbr.begin() + adj.offset[v + 1]);
  return adj;
}

MatX3i face_adjacency(const MatX3i& F) {
  // Directed edge (a -> b) of face f, corner c opposite it; the partner is the directed edge
  // (b -> a). Sorting the keys groups them; a key that occurs more than once (orientation
  // defect) gets no partner.
  struct DirEdge {
    std::uint64_t key;
    index_t face;
    int corner;
  };
  std::vector<DirEdge> de;
  de.reserve(static_cast<size_t>(F.rows()) * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      de.push_back({edge_key(F(f, (c + 1) % 3), F(f, (c + 2) % 3)), static_cast<index_t>(f), c});
  std::sort(de.begin(), de.end(),
            [](const DirEdge& x, const DirEdge& y) { return x.key < y.key || (x.key == y.key && x.face < y.face); });
  MatX3i A = MatX3i::Constant(F.rows(), 3, -1);
  auto find_unique = [&](std::uint64_t key) -> const DirEdge* {
    auto it = std::lower_bound(de.begin(), de.end(), key, [](const DirEdge& x, std::uint64_t k) { return x.key < k; });
    if (it == de.end() || it->key != key) return nullptr;
    if (it + 1 != de.end() && (it + 1)->key == key) return nullptr;
    return &*it;
  };
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const index_t a = F(f, (c + 1) % 3), b = F(f, (c + 2) % 3);
      if (!find_unique(edge_key(a, b))) continue;
      if (const DirEdge* p = find_unique(edge_key(b, a))) A(f, c) = p->face;
    }
  return A;
}

}  // namespace cf::analysis
