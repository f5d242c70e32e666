#pragma once
// Choice of the three eigenfunctions that build the spherical map.
//   1. Near-degenerate clusters (consecutive lambda_k with (lambda_{k+1} - lambda_k) /
//      lambda_{k+1} < degenerate_rel_gap) span an eigenspace in which ARPACK's basis is an
//      arbitrary rotation: each cluster is rotated by orthogonal Procrustes (SVD of
//      U_c^T M Xhat, Xhat = the M-centred coordinates with unit M-norm columns) so its
//      members align with coordinate axes.
//   2. Nodal domains (strict rule, nodal_domains.hpp) of u_1..u_6; candidates = those with
//      exactly 2 (Courant-sharp, like a coordinate function).
//   3. Over ordered triples (k_x, k_y, k_z) of distinct candidates maximise
//      sum_d |corr(u_{k_d}, X_d)| (plain Pearson with the input's x, y, z);
//      sign s_d = sign(corr). Fewer than 3 candidates: status "NODAL" (no silent fallback).
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "host/analysis/eigensolver.hpp"
#include "host/analysis/nodal_domains.hpp"
#include "host/analysis/operators.hpp"

namespace cf::analysis {

struct SelectionOptions {
  int first = 1;  ///< candidate eigenfunction indices first..last
  int last = 6;
  real_t degenerate_rel_gap = 1e-3;
  index_t small_domain_size = 3;  ///< domains of <= this many vertices are flagged
};

struct Selection {
  std::string status;                        ///< "OK" or "NODAL"
  std::array<int, 3> index = {0, 0, 0};      ///< eigen index k chosen for x, y, z (0 when NODAL)
  std::array<int, 3> sign = {1, 1, 1};       ///< s_d in {-1, +1}
  std::array<double, 3> corr = {0, 0, 0};    ///< corr(u_{k_d}, X_d) before the sign
  std::vector<int> candidates;               ///< k with exactly 2 nodal domains
  std::vector<index_t> nodal_count;          ///< last-first+1 entries: domains of u_first..u_last
  std::vector<index_t> small_domains;        ///< same layout: domains with <= small_domain_size vertices
  std::vector<std::array<int, 2>> clusters;  ///< aligned clusters as [first k, last k] (size >= 2)
  Eigen::MatrixXd corr_xyz;                  ///< (last-first+1) x 3 plain Pearson of u_k with x, y, z
  Eigen::MatrixXd aligned;                   ///< #V x (last+1) eigenvectors after Procrustes (col k = u_k)
  bool ok() const { return status == "OK"; }
};

/// eig: ascending eigenpairs with at least last+1 columns (more columns let clusters that
/// straddle u_last be aligned whole); M: the mass matrix the eigenpairs are orthonormal in;
/// V: #V x 3 input coordinates; adj: vertex_adjacency.
Selection select_eigenfunctions(const EigenResult& eig, const SparseMatrix& M, const MatX3r& V,
                                const VertexAdjacency& adj, const SelectionOptions& opt = {});

}  // namespace cf::analysis
