#pragma once
// Surface self-contact of model.md §5: penalty between surface vertices and nearby surface
// triangles, with Verlet-style proximity lists and a deterministic scatter.
//
// Index spaces: surface vertex s in [0, S) maps to volume node surf_to_node[s]; faces are
// #F x 3 row-major surface-vertex ids, counter-clockwise seen from outside.
// Positions x: #N x 3 row-major (volume nodes). Forces are added into f (#N x 3).
//
// Choices (docs/solver.md, "Contact"):
//  * proximity list of vertex s: faces within hs = hs_factor a (closest-point distance), faces
//    containing s excluded; rebuilt when any surface vertex moved more than 0.5 (hs - hc)
//    since the last rebuild. Search: nanoflann KD-tree over the CURRENT face centroids (so
//    there is no fixed box to outgrow), radius hs + max centroid-to-corner distance.
//  * rest-state pairs: a pair (s, face) that is already within hc in the reference state and
//    topologically close (the face contains a 1-ring neighbour of s) is excluded for the whole
//    run; otherwise a coarse or sliver surface would be pushed apart at t = 0.
//  * penalty, r = |q - p| < hc = hc_factor a: f = k (r - hc) (q - p)/r with spring stiffness
//    k = min(kc a^2 / hc, m_min / (4 dt^2)) (the first is model.md's kc a^2 (r-hc)/hc), kc = kc_factor K, m_min the
//    smallest lumped mass of the four nodes involved (explicit stability bound of the penalty spring); f mirrored
//    through the triangle plane when it points against the triangle's outward normal; p gets
//    +f, the triangle's corners -u f, -v f, -w f.
//  * core gating: vertices with gr = 0 (core) do not collide (references do the same).
//  * determinism: every pair's force is written to its own slot; each surface vertex then sums
//    its own slots and its corner slots (transposed list, fixed order): no atomics, bitwise
//    identical for any thread count.
//  * midplane (optional): a surface vertex starting on one side of y = y_mid that crosses it
//    gets f_y += K a^2 / hc (y_mid - y).
#include <string>
#include <vector>

#include "kernels/material.hpp"
#include "kernels/types.hpp"

namespace cf {

struct ContactParams {
  bool enabled = true;
  real_t hs_factor = 0.6;          ///< proximity radius hs = hs_factor * a
  real_t hc_factor = 0.2;          ///< contact distance hc = hc_factor * a
  real_t kc_factor = 10.0;         ///< penalty modulus kc = kc_factor * K
  bool gate_by_core = true;        ///< skip vertices whose gr == 0
  bool exclude_rest_pairs = true;  ///< see header
  bool midplane = false;
  real_t y_mid = 0.0;  ///< midplane position (normalised units)
  /// The list rebuild and the rebuild check open their own parallel region only above this
  /// many surface vertices (below it, starting the threads costs more than the loop). Not a
  /// model parameter: results do not depend on it (tests set 0 to run those loops threaded).
  index_t parallel_min_surf_verts = 2048;
};

/// Closest point q = u a + v b + w c (u + v + w = 1, all >= 0) on triangle abc to p
/// (Ericson, Real-Time Collision Detection, 5.1.5, with the barycentrics of every region).
struct TriangleClosestPoint {
  Vec3 q;
  real_t u, v, w;
};
TriangleClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

class ContactState {
 public:
  /// surf_to_node #S, faces #F x 3 (surface-vertex ids), x0 #N x 3 rest positions, a mesh
  /// spacing. Builds the rest-pair exclusions and the first proximity lists.
  void init(std::vector<index_t> surf_to_node, std::vector<index_t> faces, const real_t* x0, real_t a,
            const ContactParams& p);

  bool enabled() const { return params_.enabled && num_surf_verts() > 0; }
  index_t num_surf_verts() const { return static_cast<index_t>(surf_to_node_.size()); }

  /// Rebuilds the proximity lists at positions x (opens its own parallel region).
  void rebuild_for_surf_verts(const real_t* x);
  index_t num_rebuilds() const { return rebuilds_; }
  size64_t num_pairs() const { return static_cast<size64_t>(pair_face_.size()); }
  /// Pairs excluded as rest-state neighbours.
  size64_t num_excluded_rest_pairs() const { return static_cast<size64_t>(excl_face_.size()); }

  // ---- called from inside an OpenMP parallel region (orphaned `omp for`, barrier at end) ----
  /// Per-pair penalty forces. x #N x 3, vn0 #N grown reference nodal volume, gr #N core mask.
  /// nowait: no barrier at the end (the caller has one before reading the pair slots).
  void compute_pair_forces_for_surf_verts(const real_t* x, const real_t* vn0, const real_t* gr, real_t rho, real_t K,
                                          real_t dt, bool nowait = false);
  /// Sums the pair forces of each surface vertex (own + corner roles) and the midplane force,
  /// adds them to f (#N x 3).
  void add_forces_for_surf_verts(const real_t* x, real_t K, real_t* f);
  /// Sets *thread_flag = 1 when a surface vertex of this thread's share moved more than
  /// 0.5 (hs - hc) since the last rebuild (the step driver ORs the flags of all threads).
  void mark_moved_for_surf_verts(const real_t* x, int* thread_flag) const;

  /// Proximity list of surface vertex s (face ids, ascending).
  std::vector<index_t> pairs_of(index_t s) const;

  size64_t bytes() const;

 private:
  bool is_excluded(index_t s, index_t face) const;

  ContactParams params_;
  real_t a_ = 0, hs_ = 0, hc_ = 0;
  std::vector<index_t> surf_to_node_;            // #S
  std::vector<index_t> faces_;                   // #F x 3
  std::vector<signed char> side_;                // #S midplane side at rest (+1 / -1)
  std::vector<index_t> excl_begin_, excl_face_;  // CSR #S+1, rest-pair exclusions (sorted)
  std::vector<index_t> pair_begin_, pair_face_;  // CSR #S+1, proximity lists (sorted)
  std::vector<index_t> tr_begin_, tr_entry_;     // CSR #S+1, entries 3*pair + corner
  std::vector<real_t> pair_f_;                   // #pairs x 3 force on the vertex (0 when inactive)
  std::vector<real_t> pair_bary_;                // #pairs x 3 (u, v, w)
  std::vector<real_t> self_f_;                   // #S x 3
  std::vector<real_t> x_at_rebuild_;             // #S x 3
  index_t rebuilds_ = 0;
};

}  // namespace cf
