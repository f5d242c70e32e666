#include "host/mesh/reorder.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace cf {
namespace {

// Node adjacency in CSR form from tet edges (each node's neighbours sorted, unique).
struct Csr {
  std::vector<size64_t> start;
  std::vector<index_t> adj;
};

Csr node_graph(const TetMesh& m) {
  const index_t nn = m.num_nodes();
  std::vector<std::pair<index_t, index_t>> edges;
  edges.reserve(static_cast<size_t>(m.num_tets()) * 12);
  for (index_t e = 0; e < m.num_tets(); ++e)
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        if (i != j) edges.emplace_back(m.tets(e, i), m.tets(e, j));
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  Csr g;
  g.start.assign(static_cast<size_t>(nn) + 1, 0);
  for (auto& [a, b] : edges) ++g.start[static_cast<size_t>(a) + 1];
  std::partial_sum(g.start.begin(), g.start.end(), g.start.begin());
  g.adj.resize(edges.size());
  for (size_t i = 0; i < edges.size(); ++i) g.adj[i] = edges[i].second;
  return g;
}

// Breadth-first search from `root` over nodes not yet marked with `stamp`; returns the visit
// order and the BFS level of each visited node (aligned with the order). With `by_degree`,
// each node's unvisited neighbours are queued by increasing degree (Cuthill-McKee).
struct Bfs {
  std::vector<index_t> order;
  std::vector<int> level;
};

Bfs bfs(const Csr& g, index_t root, std::vector<int>& mark, int stamp, bool by_degree) {
  Bfs r;
  r.order.push_back(root);
  r.level.push_back(0);
  mark[static_cast<size_t>(root)] = stamp;
  std::vector<std::pair<size64_t, index_t>> nb;
  for (size_t head = 0; head < r.order.size(); ++head) {
    const index_t v = r.order[head];
    const int lv = r.level[head];
    nb.clear();
    for (size64_t k = g.start[static_cast<size_t>(v)]; k < g.start[static_cast<size_t>(v) + 1]; ++k) {
      const index_t w = g.adj[static_cast<size_t>(k)];
      if (mark[static_cast<size_t>(w)] == stamp) continue;
      mark[static_cast<size_t>(w)] = stamp;
      const size64_t deg = g.start[static_cast<size_t>(w) + 1] - g.start[static_cast<size_t>(w)];
      nb.emplace_back(by_degree ? deg : 0, w);
    }
    std::sort(nb.begin(), nb.end());
    for (auto& [deg, w] : nb) {
      r.order.push_back(w);
      r.level.push_back(lv + 1);
    }
  }
  return r;
}

}  // namespace

std::vector<index_t> rcm_node_order(const TetMesh& m) {
  const index_t nn = m.num_nodes();
  const Csr g = node_graph(m);
  // mark[v] == 1: placed in the final order. probe[v]: stamp of the last probing search that
  // visited v. A search never leaves its connected component, so the two need no mixing.
  std::vector<int> mark(static_cast<size_t>(nn), 0), probe(static_cast<size_t>(nn), 0);
  std::vector<index_t> cm;  // Cuthill-McKee order (old ids)
  cm.reserve(static_cast<size_t>(nn));
  int stamp = 0;
  auto degree = [&](index_t v) { return g.start[static_cast<size_t>(v) + 1] - g.start[static_cast<size_t>(v)]; };
  for (index_t seed = 0; seed < nn; ++seed) {
    if (mark[static_cast<size_t>(seed)] == 1) continue;
    // Pseudo-peripheral start node (George & Liu 1979): BFS, move to the min-degree node of
    // the last level, repeat while the eccentricity grows.
    index_t root = seed;
    int depth = -1;
    for (int it = 0; it < 8; ++it) {
      ++stamp;
      Bfs b = bfs(g, root, probe, stamp, false);
      const int d = b.level.back();
      if (d <= depth) break;
      depth = d;
      index_t best = root;
      size64_t bestdeg = -1;
      for (size_t i = 0; i < b.order.size(); ++i)
        if (b.level[i] == d && (bestdeg < 0 || degree(b.order[i]) < bestdeg)) {
          best = b.order[i];
          bestdeg = degree(best);
        }
      if (best == root) break;
      root = best;
    }
    Bfs b = bfs(g, root, mark, 1, true);
    cm.insert(cm.end(), b.order.begin(), b.order.end());
  }
  // Reverse Cuthill-McKee.
  std::vector<index_t> new_of_old(static_cast<size_t>(nn));
  for (size_t i = 0; i < cm.size(); ++i)
    new_of_old[static_cast<size_t>(cm[i])] = static_cast<index_t>(cm.size() - 1 - i);
  return new_of_old;
}

bool parse_node_ordering(const std::string& name, NodeOrdering* out) {
  if (name == "rcm") {
    *out = NodeOrdering::Rcm;
    return true;
  }
  if (name == "hilbert") {
    *out = NodeOrdering::Hilbert;
    return true;
  }
  return false;
}

std::uint64_t hilbert_index_3d(std::uint32_t x, std::uint32_t y, std::uint32_t z, int bits) {
  // J. Skilling, "Programming the Hilbert curve", AIP Conf. Proc. 707 (2004): axes to the
  // transposed Hilbert index in place, then interleave the bits (x most significant).
  std::uint32_t X[3] = {x, y, z};
  const std::uint32_t M = 1u << (bits - 1);
  for (std::uint32_t Q = M; Q > 1; Q >>= 1) {  // inverse undo excess work
    const std::uint32_t P = Q - 1;
    for (int i = 0; i < 3; ++i) {
      if (X[i] & Q) {
        X[0] ^= P;
      } else {
        const std::uint32_t t = (X[0] ^ X[i]) & P;
        X[0] ^= t;
        X[i] ^= t;
      }
    }
  }
  for (int i = 1; i < 3; ++i) X[i] ^= X[i - 1];  // Gray encode
  std::uint32_t t = 0;
  for (std::uint32_t Q = M; Q > 1; Q >>= 1)
    if (X[2] & Q) t ^= Q - 1;
  for (int i = 0; i < 3; ++i) X[i] ^= t;
  std::uint64_t h = 0;
  for (int b = bits - 1; b >= 0; --b)
    for (int i = 0; i < 3; ++i) h = (h << 1) | ((X[i] >> b) & 1u);
  return h;
}

std::vector<index_t> hilbert_node_order(const TetMesh& m) {
  const index_t nn = m.num_nodes();
  std::vector<index_t> new_of_old(static_cast<size_t>(nn));
  if (nn == 0) return new_of_old;
  constexpr int kBits = 21;  // 3 x 21 = 63 bits
  const Eigen::RowVector3d lo = m.nodes.colwise().minCoeff(), hi = m.nodes.colwise().maxCoeff();
  // One scale for all axes (cubic cells), so the curve's locality is isotropic.
  const double extent = (hi - lo).maxCoeff();
  const double scale = extent > 0 ? (static_cast<double>(1u << kBits) - 1) / extent : 0;
  std::vector<std::pair<std::uint64_t, index_t>> key(static_cast<size_t>(nn));
  for (index_t i = 0; i < nn; ++i) {
    std::uint32_t c[3];
    for (int a = 0; a < 3; ++a) {
      const double q = std::floor((m.nodes(i, a) - lo[a]) * scale);
      c[a] = static_cast<std::uint32_t>(std::clamp(q, 0.0, static_cast<double>((1u << kBits) - 1)));
    }
    key[static_cast<size_t>(i)] = {hilbert_index_3d(c[0], c[1], c[2], kBits), i};
  }
  std::sort(key.begin(), key.end());
  for (size_t k = 0; k < key.size(); ++k) new_of_old[static_cast<size_t>(key[k].second)] = static_cast<index_t>(k);
  return new_of_old;
}

ReorderReport reorder_for_locality(TetMesh& m, NodeOrdering ordering) {
  ReorderReport rep;
  auto bandwidth = [](const TetMesh& mm) {
    size64_t bw = 0;
    for (index_t e = 0; e < mm.num_tets(); ++e) {
      index_t lo = mm.tets.row(e).minCoeff(), hi = mm.tets.row(e).maxCoeff();
      bw = std::max<size64_t>(bw, hi - lo);
    }
    return bw;
  };
  rep.bandwidth_before = bandwidth(m);
  const index_t nn = m.num_nodes(), nt = m.num_tets();
  if (m.node_input_id.size() != static_cast<size_t>(nn) || m.tet_input_id.size() != static_cast<size_t>(nt))
    m.reset_input_ids();
  std::vector<index_t> p = ordering == NodeOrdering::Hilbert ? hilbert_node_order(m) : rcm_node_order(m);

  MatX3r nodes(nn, 3);
  std::vector<index_t> nid(static_cast<size_t>(nn));
  for (index_t i = 0; i < nn; ++i) {
    nodes.row(p[static_cast<size_t>(i)]) = m.nodes.row(i);
    nid[static_cast<size_t>(p[static_cast<size_t>(i)])] = m.node_input_id[static_cast<size_t>(i)];
  }
  for (index_t e = 0; e < nt; ++e)
    for (int k = 0; k < 4; ++k) m.tets(e, k) = p[static_cast<size_t>(m.tets(e, k))];
  for (Eigen::Index f = 0; f < m.file_triangles.rows(); ++f)
    for (int k = 0; k < 3; ++k) m.file_triangles(f, k) = p[static_cast<size_t>(m.file_triangles(f, k))];
  m.nodes = std::move(nodes);
  m.node_input_id = std::move(nid);

  // Tets by their sorted node tuple (smallest new node first): consecutive tets share nodes.
  std::vector<std::array<index_t, 4>> key(static_cast<size_t>(nt));
  for (index_t e = 0; e < nt; ++e) {
    std::array<index_t, 4> k{m.tets(e, 0), m.tets(e, 1), m.tets(e, 2), m.tets(e, 3)};
    std::sort(k.begin(), k.end());
    key[static_cast<size_t>(e)] = k;
  }
  std::vector<index_t> order(static_cast<size_t>(nt));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](index_t x, index_t y) { return key[static_cast<size_t>(x)] < key[static_cast<size_t>(y)]; });
  MatX4i tets(nt, 4);
  std::vector<int> dom(m.tet_domain.size());
  std::vector<index_t> tid(static_cast<size_t>(nt));
  for (index_t i = 0; i < nt; ++i) {
    index_t e = order[static_cast<size_t>(i)];
    tets.row(i) = m.tets.row(e);
    if (!dom.empty()) dom[static_cast<size_t>(i)] = m.tet_domain[static_cast<size_t>(e)];
    tid[static_cast<size_t>(i)] = m.tet_input_id[static_cast<size_t>(e)];
  }
  m.tets = std::move(tets);
  m.tet_domain = std::move(dom);
  m.tet_input_id = std::move(tid);
  rep.bandwidth_after = bandwidth(m);
  return rep;
}

}  // namespace cf
