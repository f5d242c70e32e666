#include "kernels/schedule.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace cf {

const char* scatter_variant_name(ScatterVariant v) {
  for (const ScatterVariantInfo& i : kScatterVariants)
    if (i.variant == v) return i.name;
  return "?";
}

ScatterMode scatter_mode(ScatterVariant v) {
  switch (v) {
    case ScatterVariant::Atomic:
      return ScatterMode::Atomic;
    case ScatterVariant::ThreadBuffers:
      return ScatterMode::ThreadBuffers;
    default:
      return ScatterMode::Direct;
  }
}

bool parse_scatter_variant(const std::string& s, ScatterVariant* out) {
  for (const ScatterVariantInfo& i : kScatterVariants)
    if (s == i.name) {
      *out = i.variant;
      return true;
    }
  return false;
}

std::string scatter_variant_names() {
  std::string names;
  for (const ScatterVariantInfo& i : kScatterVariants) names += (names.empty() ? "" : ", ") + std::string(i.name);
  return names;
}

namespace {

// Greedy colouring of "items" (blocks or tets), each a set of nodes: item_nodes(i, f) calls
// f(node) for every node of item i. Items are coloured in index order, each with the smallest
// colour not yet present at any of its nodes. Returns the colour per item.
template <class ItemNodes>
std::vector<index_t> greedy_colour(index_t num_items, index_t num_nodes, ItemNodes item_nodes) {
  // used[node]: the colours already present at the node, in order of first use (a short
  // vector per node: setup only).
  std::vector<std::vector<index_t>> used(static_cast<size_t>(num_nodes));
  std::vector<index_t> colour(static_cast<size_t>(num_items), 0);
  std::vector<char> forbidden;
  for (index_t i = 0; i < num_items; ++i) {
    std::fill(forbidden.begin(), forbidden.end(), 0);
    item_nodes(i, [&](index_t n) {
      for (index_t c : used[static_cast<size_t>(n)]) {
        if (static_cast<size_t>(c) >= forbidden.size()) forbidden.resize(static_cast<size_t>(c) + 1, 0);
        forbidden[static_cast<size_t>(c)] = 1;
      }
    });
    index_t c = 0;
    while (static_cast<size_t>(c) < forbidden.size() && forbidden[static_cast<size_t>(c)]) ++c;
    colour[static_cast<size_t>(i)] = c;
    item_nodes(i, [&](index_t n) {
      auto& u = used[static_cast<size_t>(n)];
      if (std::find(u.begin(), u.end(), c) == u.end()) u.push_back(c);
    });
  }
  return colour;
}

void group_blocks_by_colour(const std::vector<index_t>& block_colour, ElemSchedule& s) {
  const index_t nc = block_colour.empty() ? 0 : *std::max_element(block_colour.begin(), block_colour.end()) + 1;
  s.colour_begin.assign(static_cast<size_t>(nc) + 1, 0);
  for (index_t c : block_colour) ++s.colour_begin[static_cast<size_t>(c) + 1];
  for (index_t c = 0; c < nc; ++c) s.colour_begin[static_cast<size_t>(c) + 1] += s.colour_begin[static_cast<size_t>(c)];
  s.colour_blocks.assign(block_colour.size(), 0);
  std::vector<index_t> pos(s.colour_begin.begin(), s.colour_begin.end() - 1);
  for (index_t b = 0; b < static_cast<index_t>(block_colour.size()); ++b)
    s.colour_blocks[static_cast<size_t>(pos[static_cast<size_t>(block_colour[static_cast<size_t>(b)])]++)] = b;
}

}  // namespace

ElemSchedule build_block_colour_schedule_for_elems(const std::vector<index_t>& tets, index_t num_nodes,
                                                   index_t block_size) {
  if (block_size <= 0) throw std::invalid_argument("block_size must be positive");
  const index_t nt = static_cast<index_t>(tets.size() / 4);
  ElemSchedule s;
  s.perm.resize(static_cast<size_t>(nt));
  std::iota(s.perm.begin(), s.perm.end(), 0);
  for (index_t b = 0; b < nt; b += block_size) s.block_begin.push_back(b);
  s.block_begin.push_back(nt);
  const index_t nb = s.num_blocks();
  auto colour = greedy_colour(nb, num_nodes, [&](index_t b, auto&& f) {
    for (index_t e = s.block_begin[static_cast<size_t>(b)]; e < s.block_begin[static_cast<size_t>(b) + 1]; ++e)
      for (int a = 0; a < 4; ++a) f(tets[4 * static_cast<size_t>(e) + a]);
  });
  group_blocks_by_colour(colour, s);
  return s;
}

ElemSchedule build_elem_colour_schedule_for_elems(const std::vector<index_t>& tets, index_t num_nodes, index_t chunk) {
  if (chunk <= 0) throw std::invalid_argument("chunk must be positive");
  const index_t nt = static_cast<index_t>(tets.size() / 4);
  auto colour = greedy_colour(nt, num_nodes, [&](index_t e, auto&& f) {
    for (int a = 0; a < 4; ++a) f(tets[4 * static_cast<size_t>(e) + a]);
  });
  ElemSchedule s;
  s.perm.resize(static_cast<size_t>(nt));
  std::iota(s.perm.begin(), s.perm.end(), 0);
  std::stable_sort(s.perm.begin(), s.perm.end(), [&](index_t a, index_t b) {
    return colour[static_cast<size_t>(a)] < colour[static_cast<size_t>(b)];
  });
  std::vector<index_t> block_colour;
  index_t k = 0;
  while (k < nt) {
    const index_t c = colour[static_cast<size_t>(s.perm[static_cast<size_t>(k)])];
    index_t end = k;
    while (end < nt && end - k < chunk && colour[static_cast<size_t>(s.perm[static_cast<size_t>(end)])] == c) ++end;
    s.block_begin.push_back(k);
    block_colour.push_back(c);
    k = end;
  }
  s.block_begin.push_back(nt);
  group_blocks_by_colour(block_colour, s);
  return s;
}

ElemSchedule build_uncoloured_schedule_for_elems(index_t num_tets, index_t block_size) {
  if (block_size <= 0) throw std::invalid_argument("block_size must be positive");
  ElemSchedule s;
  s.perm.resize(static_cast<size_t>(num_tets));
  std::iota(s.perm.begin(), s.perm.end(), 0);
  for (index_t b = 0; b < num_tets; b += block_size) s.block_begin.push_back(b);
  s.block_begin.push_back(num_tets);
  s.colour_begin = {0, s.num_blocks()};
  s.colour_blocks.resize(static_cast<size_t>(s.num_blocks()));
  std::iota(s.colour_blocks.begin(), s.colour_blocks.end(), 0);
  return s;
}

std::string check_schedule_colouring(const ElemSchedule& s, const std::vector<index_t>& tets, index_t num_nodes) {
  std::vector<index_t> owner(static_cast<size_t>(num_nodes), -1);
  for (index_t c = 0; c < s.num_colours(); ++c) {
    std::fill(owner.begin(), owner.end(), -1);
    for (index_t i = s.colour_begin[static_cast<size_t>(c)]; i < s.colour_begin[static_cast<size_t>(c) + 1]; ++i) {
      const index_t b = s.colour_blocks[static_cast<size_t>(i)];
      for (index_t e = s.block_begin[static_cast<size_t>(b)]; e < s.block_begin[static_cast<size_t>(b) + 1]; ++e)
        for (int a = 0; a < 4; ++a) {
          const index_t n = tets[4 * static_cast<size_t>(e) + a];
          index_t& o = owner[static_cast<size_t>(n)];
          if (o >= 0 && o != b)
            return "colour " + std::to_string(c) + ": node " + std::to_string(n) + " is touched by blocks " +
                   std::to_string(o) + " and " + std::to_string(b);
          o = b;
        }
    }
  }
  return {};
}

}  // namespace cf
