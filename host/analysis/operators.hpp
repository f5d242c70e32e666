#pragma once
// P1 finite-element operators of a triangle surface (libigl cotmatrix/massmatrix habits, but
// with the stiffness sign positive semi-definite).
//   K   #V x #V  stiffness:  K_ij = -1/2 (cot alpha_ij + cot beta_ij) for an edge (i, j),
//                K_ii = -sum_j K_ij.  Positive semi-definite, K 1 = 0, scale-invariant.
//                (K V)_i = 2 H_i n_i A_i approximately (A2, textures.hpp).
//   M   #V x #V  consistent mass: per triangle of area A, A/6 on the diagonal and A/12 off it.
//   ML  #V       lumped mass: A/3 to each corner (diagonal of the row sums of M).
//   Amix #V      Meyer et al. (2003) mixed Voronoi area: Voronoi cell inside non-obtuse
//                triangles, A/2 at an obtuse corner, A/4 at the other two corners of an
//                obtuse triangle. sum Amix = sum ML = 1^T M 1 = total (clamped) area.
// Eigenproblem convention (eigensolver.hpp): K u = lambda M u, lambda >= 0.
// Degenerate triangles: the area used in cotangents and masses is max(A, clamp_rel * mean A)
// (LaPy clamps at 1e-4 x mean area), so collapsed elements from simulations do not produce
// Inf/NaN. Assembly: one thread-parallel pass writes 9 triplets per triangle at fixed slots,
// then setFromTriplets sums them in slot order: bitwise deterministic for any thread count.
//
// The mass-matrix choice (MassKind and kMassKinds below) is the one list every reader of a mass
// name uses: `compare --mass`, `analyze --mass`, the study's [analysis] mass.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <string>
#include <string_view>

#include "host/core/error.hpp"
#include "host/mesh/surface_mesh.hpp"

namespace cf::analysis {

/// The mass matrix of the heat smoothing and of the eigenproblem K u = lambda M u.
enum class MassKind { Consistent, Lumped };

struct MassKindInfo {
  MassKind kind;
  std::string_view name;
  std::string_view description;
};
/// Every mass choice; the first is the default of every reader.
inline constexpr std::array<MassKindInfo, 2> kMassKinds{{
    {MassKind::Consistent, "consistent", "the P1 consistent mass matrix M (A/6 diagonal, A/12 off it)"},
    {MassKind::Lumped, "lumped", "the lumped (diagonal) mass ML (A/3 to each corner)"},
}};
inline constexpr MassKind kDefaultMass = kMassKinds[0].kind;

inline std::string to_string(MassKind m) {
  for (const MassKindInfo& i : kMassKinds)
    if (i.kind == m) return std::string(i.name);
  return "?";
}
/// "consistent, lumped"
inline std::string mass_names() {
  std::string s;
  for (const MassKindInfo& i : kMassKinds) s += (s.empty() ? "" : ", ") + std::string(i.name);
  return s;
}
/// The mass named `name`; UsageError "<where>: 'X' is not one of: consistent, lumped" otherwise.
inline MassKind parse_mass(std::string_view name, const std::string& where) {
  for (const MassKindInfo& i : kMassKinds)
    if (i.name == name) return i.kind;
  throw UsageError(where + ": '" + std::string(name) + "' is not one of: " + mass_names());
}

using SparseMatrix = Eigen::SparseMatrix<double>;  ///< column-major, int indices

struct OperatorOptions {
  real_t area_clamp_rel = 1e-4;  ///< clamp each triangle area below this x mean area
};

struct SurfaceOperators {
  SparseMatrix K;              ///< #V x #V stiffness (PSD)
  SparseMatrix M;              ///< #V x #V consistent mass
  Eigen::VectorXd ML;          ///< #V lumped mass
  Eigen::VectorXd area_mixed;  ///< #V Meyer mixed Voronoi areas
  Eigen::VectorXd face_area;   ///< #F raw (unclamped) triangle areas
  index_t clamped_faces = 0;   ///< triangles whose area was clamped
  real_t total_area = 0;       ///< sum of clamped areas (= 1^T M 1)
};

/// Raw triangle areas (#F).
Eigen::VectorXd triangle_areas(const SurfaceMesh& s);

/// Assembles K, M, ML and the mixed areas in one pass.
SurfaceOperators assemble_operators(const SurfaceMesh& s, const OperatorOptions& opt = {});

/// Diagonal sparse matrix of a lumped mass vector (#V x #V).
SparseMatrix diagonal_matrix(const Eigen::VectorXd& d);

}  // namespace cf::analysis
