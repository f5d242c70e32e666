#pragma once
// Element schedules for the atomic-free nodal scatter.
//
// A schedule partitions the tets (in the solver's element order) into *blocks* of contiguous
// tets and groups the blocks into *colours* such that no two blocks of one colour touch a
// common node. Executing one colour as an `omp for` over its blocks, each block sequentially,
// adds every tet's contribution to a node in an order fixed by the schedule alone, so the sums
// are bitwise identical for any thread count.
//
// Layouts:
//   tets          #T x 4 row-major node ids (the solver's element order)
//   perm          #T     element order of the schedule: schedule position k holds input tet
//                        perm[k]. Identity for block colouring; sorted by colour for element
//                        colouring (the solver stores its element arrays in this order).
//   block_begin   #B+1   block b covers schedule positions [block_begin[b], block_begin[b+1])
//   colour_begin  #C+1   colour c holds blocks colour_blocks[colour_begin[c] .. colour_begin[c+1])
//   colour_blocks #B     block ids grouped by colour, ascending within a colour
#include <array>
#include <string>
#include <vector>

#include "kernels/types.hpp"

namespace cf {

/// How element loops add their per-node results.
enum class ScatterVariant {
  BlockColoured,    ///< default: coloured blocks of contiguous tets; deterministic, no atomics
  ElementColoured,  ///< greedy element colouring, chunks of one colour; deterministic
  Atomic,           ///< `omp atomic` adds; result depends on thread timing (benchmark/cross-check)
  ThreadBuffers,    ///< one nodal buffer per thread, reduced in thread order; deterministic
                    ///< for a fixed thread count only
  Serial,           ///< one thread, tets in order: the reference assembly of the tests
};

/// How the element kernels add their per-node results, which follows from the variant: plain
/// `+=` into the shared nodal arrays (coloured and serial schedules), `omp atomic` adds, or
/// plain `+=` into the thread's own buffers that a node loop then reduces in thread order.
enum class ScatterMode { Direct, Atomic, ThreadBuffers };
ScatterMode scatter_mode(ScatterVariant v);

/// The scatter choices by name (config key solver.scatter, bench_solver --variants): the one
/// list that the names, the parser and the config's error message come from.
struct ScatterVariantInfo {
  ScatterVariant variant;
  const char* name;
};
inline constexpr std::array<ScatterVariantInfo, 5> kScatterVariants{{{ScatterVariant::BlockColoured, "block"},
                                                                     {ScatterVariant::ElementColoured, "element"},
                                                                     {ScatterVariant::Atomic, "atomic"},
                                                                     {ScatterVariant::ThreadBuffers, "thread-buffers"},
                                                                     {ScatterVariant::Serial, "serial"}}};

const char* scatter_variant_name(ScatterVariant v);
/// Parses one of the kScatterVariants names; returns false if unknown.
bool parse_scatter_variant(const std::string& s, ScatterVariant* out);
/// "block, element, atomic, thread-buffers, serial".
std::string scatter_variant_names();

struct ElemSchedule {
  std::vector<index_t> perm;
  std::vector<index_t> block_begin;
  std::vector<index_t> colour_begin;
  std::vector<index_t> colour_blocks;

  index_t num_blocks() const { return static_cast<index_t>(block_begin.size()) - 1; }
  index_t num_colours() const { return static_cast<index_t>(colour_begin.size()) - 1; }
};

/// Blocks of `block_size` contiguous tets (in input order), greedily coloured in block order
/// (each block takes the smallest colour not used by an earlier block sharing a node).
/// tets: #T x 4 row-major; num_nodes: N.
ElemSchedule build_block_colour_schedule_for_elems(const std::vector<index_t>& tets, index_t num_nodes,
                                                   index_t block_size);

/// Greedy element colouring in tet order (no two tets of a colour share a node); perm sorts
/// the tets by colour (stable), and every colour is cut into blocks of `chunk` tets.
ElemSchedule build_elem_colour_schedule_for_elems(const std::vector<index_t>& tets, index_t num_nodes, index_t chunk);

/// One colour holding blocks of `block_size` contiguous tets (atomic / thread-buffer / serial).
ElemSchedule build_uncoloured_schedule_for_elems(index_t num_tets, index_t block_size);

/// Checks the colouring invariant: returns "" when no node is touched by two different blocks
/// of one colour, else a message naming the colour, the node and the two blocks.
/// tets are in schedule order (tets_in_schedule_order[k] = tets of input tet perm[k]).
std::string check_schedule_colouring(const ElemSchedule& s, const std::vector<index_t>& tets_in_schedule_order,
                                     index_t num_nodes);

}  // namespace cf
