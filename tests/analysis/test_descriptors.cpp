// Fold descriptors (host/analysis/descriptors.hpp): principal curvatures, shape index and
// curvedness on surfaces with known curvature, sulcal depth on a dented box whose hull is
// known, the fold wavelength of spheres with spherical-harmonic bumps, and the texture table.
#include <gtest/gtest.h>
#include <omp.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <vector>

#include "host/analysis/analysis_h5.hpp"
#include "host/analysis/compare.hpp"
#include "host/analysis/descriptors.hpp"
#include "host/analysis/icosphere.hpp"
#include "host/analysis/smoothing.hpp"
#include "host/analysis/textures.hpp"
#include "host/output/h5file.hpp"
#include "host/output/surface_analysis.hpp"

namespace cf::analysis {
namespace {

SurfaceMesh from_lists(const std::vector<Eigen::Vector3d>& P, const std::vector<Eigen::Vector3i>& T) {
  SurfaceMesh s;
  s.V.resize(static_cast<Eigen::Index>(P.size()), 3);
  for (size_t i = 0; i < P.size(); ++i) s.V.row(static_cast<Eigen::Index>(i)) = P[i].transpose();
  s.F.resize(static_cast<Eigen::Index>(T.size()), 3);
  for (size_t f = 0; f < T.size(); ++f) s.F.row(static_cast<Eigen::Index>(f)) = T[f].transpose();
  return s;
}

// Grid vertex (i, j) of an ni x nj grid (ni + 1 by nj + 1 vertices) at index i * (nj + 1) + j,
// two triangles per cell counter-clockwise in (i, j). With `wrap_i` column ni is column 0.
std::vector<Eigen::Vector3i> grid_triangles(int ni, int nj, bool wrap_i) {
  auto id = [&](int i, int j) { return (wrap_i ? i % ni : i) * (nj + 1) + j; };
  std::vector<Eigen::Vector3i> T;
  for (int i = 0; i < ni; ++i)
    for (int j = 0; j < nj; ++j) {
      T.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      T.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return T;
}

// Open tube x^2 + y^2 = r^2, |z| <= 1, normals outward (i around the axis, j along +z).
SurfaceMesh tube(double r, int n_around, int n_along) {
  std::vector<Eigen::Vector3d> P;
  for (int i = 0; i < n_around; ++i)
    for (int j = 0; j <= n_along; ++j) {
      const double th = 2 * std::numbers::pi * i / n_around;
      P.emplace_back(r * std::cos(th), r * std::sin(th), -1.0 + 2.0 * j / n_along);
    }
  return from_lists(P, grid_triangles(n_around, n_along, true));
}

// The saddle z = (x^2 - y^2)/2 over [-0.5, 0.5]^2 (n even), normals towards +z; the index of
// the centre vertex (the origin) is returned in *centre.
SurfaceMesh saddle(int n, Eigen::Index* centre) {
  std::vector<Eigen::Vector3d> P;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double x = -0.5 + double(i) / n, y = -0.5 + double(j) / n;
      P.emplace_back(x, y, 0.5 * (x * x - y * y));
    }
  *centre = (n / 2) * (n + 1) + n / 2;
  return from_lists(P, grid_triangles(n, n, false));
}

// The cube [0,1]^3 with n x n grid faces (outward), the top face pushed in as an inverted
// pyramid: z = 1 - d (1 - m), m = max(|2x - 1|, |2y - 1|). The hull is the cube, so a top
// vertex's depth is d (1 - m) (the side planes are at least (1 - m)/2 away, d <= 0.5); every
// other vertex is on the hull. *expected gets the depths.
SurfaceMesh dented_box(int n, double d, std::vector<double>* expected) {
  std::vector<Eigen::Vector3d> P;
  std::vector<Eigen::Vector3i> T;
  std::map<std::array<long, 3>, int> id;
  auto vid = [&](const Eigen::Vector3d& p) {
    const std::array<long, 3> k = {std::lround(p.x() * n), std::lround(p.y() * n), std::lround(p.z() * n)};
    auto it = id.find(k);
    if (it != id.end()) return it->second;
    P.push_back(p);
    id.emplace(k, static_cast<int>(P.size()) - 1);
    return static_cast<int>(P.size()) - 1;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          int q[4];
          const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
          for (int c = 0; c < 4; ++c) {
            Eigen::Vector3d p;
            p[axis] = side;
            p[u] = double(i + di[c]) / n;
            p[v] = double(j + dj[c]) / n;
            q[c] = vid(p);
          }
          // (u, v, axis) is right-handed: counter-clockwise in (u, v) faces +axis.
          if (side == 1) {
            T.emplace_back(q[0], q[1], q[2]);
            T.emplace_back(q[0], q[2], q[3]);
          } else {
            T.emplace_back(q[0], q[2], q[1]);
            T.emplace_back(q[0], q[3], q[2]);
          }
        }
    }
  expected->assign(P.size(), 0.0);
  for (size_t i = 0; i < P.size(); ++i) {
    Eigen::Vector3d& p = P[i];
    if (p.z() != 1.0) continue;
    const double m = std::max(std::abs(2 * p.x() - 1), std::abs(2 * p.y() - 1));
    p.z() = 1.0 - d * (1.0 - m);
    (*expected)[i] = d * (1.0 - m);
  }
  return from_lists(P, T);
}

// Unit icosphere directions pushed to r = 1 + eps Y_lm (real, orthonormal), Y from the C++
// special functions (independent of real_spherical_harmonics).
SurfaceMesh bumpy_sphere(int levels, int l, int m, double eps) {
  SurfaceMesh s = make_icosphere(levels, 1.0);
  const double fact = std::tgamma(l - m + 1.0) / std::tgamma(l + m + 1.0);
  const double norm = std::sqrt((2 * l + 1) / (4 * std::numbers::pi) * fact) * (m > 0 ? std::numbers::sqrt2 : 1.0);
  for (Eigen::Index i = 0; i < s.V.rows(); ++i) {
    const Eigen::Vector3d d = s.V.row(i).normalized();
    const double y = norm * std::assoc_legendre(l, m, d.z()) * std::cos(m * std::atan2(d.y(), d.x()));
    s.V.row(i) = (1.0 + eps * y) * d.transpose();
  }
  return s;
}

TEST(Descriptors, SphereHasEqualPrincipalCurvaturesOneOverRShapeIndexOneNoDepth) {
  const double r = 2.5;
  const SurfaceMesh s = make_icosphere(5, r);
  const PrincipalCurvatures k = principal_curvatures(s, vertex_normals_area_weighted(s));
  const Eigen::VectorXd si = shape_index(k), cv = curvedness(k), sd = sulcal_depth(s);
  double ek = 0, esi = 0, ecv = 0;
  for (Eigen::Index i = 0; i < s.V.rows(); ++i) {
    ek = std::max({ek, std::abs(k.k1[i] * r - 1), std::abs(k.k2[i] * r - 1)});
    esi = std::max(esi, std::abs(si[i] - 1));
    ecv = std::max(ecv, std::abs(cv[i] * r - 1));
  }
  // Worst vertex of the icosphere (irregular triangles; area-weighted normals are not radial
  // there): measured 6.7e-2 for k, 2.2e-2 for SI, 6.3e-2 for CV.
  EXPECT_LT(ek, 8e-2);
  EXPECT_LT(esi, 3e-2);
  EXPECT_LT(ecv, 8e-2);
  EXPECT_LT(sd.cwiseAbs().maxCoeff(), 1e-12 * r);  // every vertex is a hull vertex
  EXPECT_GE(sd.minCoeff(), 0.0);
}

TEST(Descriptors, InsideOutSphereIsACupWithNegativeCurvatures) {
  SurfaceMesh s = make_icosphere(4, 1.0);
  s.F.col(1).swap(s.F.col(2));  // normals inward: the sphere seen from its centre
  const PrincipalCurvatures k = principal_curvatures(s, vertex_normals_area_weighted(s));
  const Eigen::VectorXd si = shape_index(k);
  EXPECT_LT(k.k1.maxCoeff(), -0.9);  // measured -0.933 .. -1.056 (levels 4)
  EXPECT_GT(k.k2.minCoeff(), -1.1);
  EXPECT_LT(si.maxCoeff(), -0.97);  // measured -0.978
}

TEST(Descriptors, CylinderHasShapeIndexOneHalfAndCurvednessOneOverRSqrt2) {
  const double r = 0.5;
  const int na = 96, nz = 40;
  const SurfaceMesh s = tube(r, na, nz);
  const PrincipalCurvatures k = principal_curvatures(s, vertex_normals_area_weighted(s));
  const Eigen::VectorXd si = shape_index(k), cv = curvedness(k);
  int checked = 0;
  for (int i = 0; i < na; ++i)
    for (int j = 5; j <= nz - 5; ++j) {  // away from the open ends
      const Eigen::Index v = i * (nz + 1) + j;
      EXPECT_NEAR(k.k1[v], 1 / r, 2e-3 / r);
      EXPECT_NEAR(k.k2[v], 0.0, 2e-3 / r);
      EXPECT_NEAR(si[v], 0.5, 1e-3);
      EXPECT_NEAR(cv[v], 1 / (r * std::numbers::sqrt2), 2e-3 / r);
      ++checked;
    }
  EXPECT_EQ(checked, na * (nz - 9));
}

TEST(Descriptors, SaddleAtTheOriginHasShapeIndexZeroAndCurvednessOne) {
  Eigen::Index c = 0;
  const SurfaceMesh s = saddle(60, &c);
  ASSERT_LT(s.V.row(c).norm(), 1e-15);
  const PrincipalCurvatures k = principal_curvatures(s, vertex_normals_area_weighted(s));
  EXPECT_NEAR(k.k1[c], 1.0, 1e-2);
  EXPECT_NEAR(k.k2[c], -1.0, 1e-2);
  EXPECT_NEAR(shape_index(k)[c], 0.0, 5e-3);
  EXPECT_NEAR(curvedness(k)[c], 1.0, 1e-2);
}

TEST(Descriptors, ShapeIndexAndCurvednessFollowKoenderinksFormulas) {
  PrincipalCurvatures k;
  k.k1 = Eigen::Vector4d(1, 1, 0, 0);
  k.k2 = Eigen::Vector4d(1, -1, -1, 0);
  const Eigen::VectorXd si = shape_index(k), cv = curvedness(k);
  EXPECT_DOUBLE_EQ(si[0], 1.0);   // cap
  EXPECT_DOUBLE_EQ(si[1], 0.0);   // symmetric saddle
  EXPECT_DOUBLE_EQ(si[2], -0.5);  // rut (concave cylinder)
  EXPECT_DOUBLE_EQ(si[3], 0.0);   // plane
  EXPECT_DOUBLE_EQ(cv[0], 1.0);
  EXPECT_DOUBLE_EQ(cv[2], std::sqrt(0.5));
  EXPECT_DOUBLE_EQ(cv[3], 0.0);
}

TEST(Descriptors, SulcalDepthOfADentedBoxIsTheDentDepth) {
  std::vector<double> expected;
  const double d = 0.3;
  const SurfaceMesh s = dented_box(12, d, &expected);
  const Eigen::VectorXd sd = sulcal_depth(s);
  double err = 0, deepest = 0;
  for (Eigen::Index i = 0; i < s.V.rows(); ++i) {
    err = std::max(err, std::abs(sd[i] - expected[static_cast<size_t>(i)]));
    deepest = std::max(deepest, sd[i]);
  }
  EXPECT_LT(err, 1e-12);
  EXPECT_NEAR(deepest, d, 1e-12);  // the centre of the top face (n even)
}

TEST(Descriptors, SulcalDepthEqualsTheMinimumOverAllHullPlanes) {
  // The KD-tree search against a scan of every hull facet, on a folded surface.
  const SurfaceMesh s = make_brainlike_surface(5, 0.06, 11.0);
  const ConvexHull h = convex_hull(s.V);
  const Eigen::VectorXd sd = sulcal_depth(s, h);
  double err = 0;
  for (Eigen::Index i = 0; i < s.V.rows(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index f = 0; f < h.F.rows(); ++f) {
      const Eigen::Vector3d a = s.V.row(h.F(f, 0)), b = s.V.row(h.F(f, 1)), c = s.V.row(h.F(f, 2));
      const Eigen::Vector3d n = (b - a).cross(c - a);
      if (n.norm() == 0) continue;
      best = std::min(best, n.normalized().dot(a - s.V.row(i).transpose()));
    }
    err = std::max(err, std::abs(sd[i] - std::max(best, 0.0)));
  }
  EXPECT_LT(err, 1e-14);           // the same planes, rounded differently (measured 3.3e-16)
  EXPECT_GT(sd.maxCoeff(), 0.02);  // the surface has sulci
  // Hull vertices are on the boundary: exactly 0, not the rounding of some facet's plane.
  int on_hull = 0;
  for (Eigen::Index f = 0; f < h.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(sd[h.F(f, k)], 0.0);
      ++on_hull;
    }
  EXPECT_GT(on_hull, 0);
}

TEST(Descriptors, RealSphericalHarmonicsAreOrthonormalAndMatchTheLegendreFunctions) {
  const int L = 8, nc = (L + 1) * (L + 1);
  // Values against std::assoc_legendre (no Condon-Shortley phase, like ours).
  const Eigen::Vector3d p = Eigen::Vector3d(0.3, -0.5, 0.7).normalized();
  std::vector<double> y(nc);
  real_spherical_harmonics(p, L, y.data());
  const double th = std::acos(p.z()), ph = std::atan2(p.y(), p.x());
  for (int l = 0; l <= L; ++l)
    for (int m = 0; m <= l; ++m) {
      const double n =
          std::sqrt((2 * l + 1) / (4 * std::numbers::pi) * std::tgamma(l - m + 1.0) / std::tgamma(l + m + 1.0));
      const double P = n * std::assoc_legendre(l, m, std::cos(th));
      if (m == 0) {
        EXPECT_NEAR(y[l * l + l], P, 1e-13) << l;
      } else {
        EXPECT_NEAR(y[l * l + l + m], std::numbers::sqrt2 * P * std::cos(m * ph), 1e-13) << l << " " << m;
        EXPECT_NEAR(y[l * l + l - m], std::numbers::sqrt2 * P * std::sin(m * ph), 1e-13) << l << " " << -m;
      }
    }
  // Gram matrix by quadrature on a fine icosphere (lumped spherical areas).
  const SurfaceMesh s = make_icosphere(6, 1.0);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(s.V.rows());
  for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
    const Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
    const double om = 2 * std::atan2(a.dot(b.cross(c)), 1 + a.dot(b) + b.dot(c) + c.dot(a));
    for (int k = 0; k < 3; ++k) w[s.F(f, k)] += om / 3;
  }
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(nc, nc);
  for (Eigen::Index i = 0; i < s.V.rows(); ++i) {
    real_spherical_harmonics(s.V.row(i).transpose(), L, y.data());
    const Eigen::Map<const Eigen::VectorXd> yy(y.data(), nc);
    G += w[i] * yy * yy.transpose();
  }
  EXPECT_LT((G - Eigen::MatrixXd::Identity(nc, nc)).cwiseAbs().maxCoeff(), 2e-3);
}

TEST(Descriptors, WavelengthOfASphereWithBumpsOfDegreeLIsTwoPiOverSqrtLLPlusOne) {
  CompareOptions opt;
  for (const auto& [l, m] : {std::pair{8, 0}, std::pair{14, 5}}) {
    const SurfaceMesh s = bumpy_sphere(5, l, m, 0.02);
    const SurfaceAnalysis r = analyze_surface(s, opt, 0.0);
    ASSERT_EQ(r.status, "OK");
    const FoldWavelength& w = r.wavelength;
    ASSERT_EQ(w.status, "OK") << l;
    EXPECT_EQ(w.l_max, 50);  // floor(sqrt(10242 / 4))
    EXPECT_EQ(w.degree, l);
    const double expect = 2 * std::numbers::pi / std::sqrt(l * (l + 1.0));
    EXPECT_NEAR(w.wavelength / expect, 1.0, 5e-3) << l;
    EXPECT_NEAR(w.radius, 1.0, 5e-3);
    // The bump's degree holds almost all of the band's power.
    EXPECT_GT(w.power[l] / w.power.segment(w.l_min, w.l_max - w.l_min + 1).sum(), 0.9) << l;
  }
}

TEST(Descriptors, WavelengthStatusesAndTheSameBitsForAnyThreadCount) {
  const SurfaceMesh s = bumpy_sphere(4, 6, 2, 0.03);
  const Eigen::VectorXd H = Eigen::VectorXd::Constant(s.V.rows(), 2.0);
  const MatX3r S = s.V.rowwise().normalized();
  EXPECT_EQ(fold_wavelength(MatX3r(), s.F, H, 4 * std::numbers::pi).status, "NO-MAP");
  EXPECT_EQ(fold_wavelength(S, s.F, H, 4 * std::numbers::pi).status, "FLAT");
  WavelengthOptions hi;
  hi.l_min = 30;  // above sqrt(2562 / 4) = 25
  EXPECT_EQ(fold_wavelength(S, s.F, H, 4 * std::numbers::pi, hi).status, "COARSE");
  WavelengthOptions bad;
  bad.l_min = 0;
  EXPECT_THROW(fold_wavelength(S, s.F, H, 1.0, bad), UsageError);

  const Eigen::VectorXd H2 = mean_curvature_cotangent(s, assemble_operators(s), vertex_normals_area_weighted(s));
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const FoldWavelength w1 = fold_wavelength(S, s.F, H2, 4 * std::numbers::pi);
  omp_set_num_threads(2);
  const FoldWavelength w2 = fold_wavelength(S, s.F, H2, 4 * std::numbers::pi);
  omp_set_num_threads(saved);
  EXPECT_EQ(w1.degree, 6);
  ASSERT_EQ(w1.power.size(), w2.power.size());
  for (Eigen::Index l = 0; l < w1.power.size(); ++l) EXPECT_EQ(w1.power[l], w2.power[l]);
}

TEST(Descriptors, WavelengthSpectrumHasTheBitsOfTheSumOfPointHarmonics) {
  // fold_wavelength evaluates the harmonics four vertices at a time, a vertex in any of the four
  // lanes; the spectrum must equal, bit for bit, the sum of the single-point
  // real_spherical_harmonics (always lane 0) in the same order (64 blocks of vertices, each
  // summed in vertex order, then the blocks in order). 2 562 vertices: blocks of 41, so the
  // last group of each block is padded.
  const SurfaceMesh s = bumpy_sphere(4, 6, 2, 0.03);
  const MatX3r S = s.V.rowwise().normalized();
  const Eigen::VectorXd H = mean_curvature_cotangent(s, assemble_operators(s), vertex_normals_area_weighted(s));
  const FoldWavelength w = fold_wavelength(S, s.F, H, 4 * std::numbers::pi);
  ASSERT_EQ(w.status, "OK");
  const Eigen::Index nv = s.V.rows();
  Eigen::VectorXd wt = Eigen::VectorXd::Zero(nv);
  for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
    const Eigen::Vector3d a = S.row(s.F(f, 0)), b = S.row(s.F(f, 1)), c = S.row(s.F(f, 2));
    const double om = std::abs(2.0 * std::atan2(a.dot(b.cross(c)), 1.0 + a.dot(b) + b.dot(c) + c.dot(a)));
    for (int k = 0; k < 3; ++k) wt[s.F(f, k)] += om / 3.0;
  }
  double wsum = 0, hsum = 0;
  for (Eigen::Index i = 0; i < nv; ++i) {
    wsum += wt[i];
    hsum += wt[i] * H[i];
  }
  const double hbar = hsum / wsum;
  const int L = w.l_max, nc = (L + 1) * (L + 1);
  const Eigen::Index chunk = (nv + 63) / 64;
  Eigen::VectorXd c = Eigen::VectorXd::Zero(nc);
  std::vector<double> y(static_cast<size_t>(nc));
  for (Eigen::Index blk = 0; blk < 64; ++blk) {
    Eigen::VectorXd part = Eigen::VectorXd::Zero(nc);
    for (Eigen::Index i = blk * chunk; i < std::min(nv, (blk + 1) * chunk); ++i) {
      const double g = wt[i] * (H[i] - hbar);
      if (g == 0) continue;
      real_spherical_harmonics(S.row(i).transpose(), L, y.data());
      for (int k = 0; k < nc; ++k) part[k] += g * y[static_cast<size_t>(k)];
    }
    c += part;
  }
  for (int l = 1; l <= L; ++l) {
    double p = 0;
    for (int m = -l; m <= l; ++m) p += c[l * l + l + m] * c[l * l + l + m];
    EXPECT_EQ(w.power[l], p) << l;
  }
}

TEST(Descriptors, EveryDescriptorIsATextureOfTheComparisonAndTheAnalysisFile) {
  const SurfaceMesh a = make_brainlike_surface(4, 0.04, 9.0);
  for (TextureKind t : {TextureKind::SulcalDepth, TextureKind::ShapeIndex, TextureKind::Curvedness}) {
    EXPECT_EQ(parse_texture(to_string(t), "x"), t);
    CompareOptions opt;
    opt.texture = t;
    const CompareResult r = compare_surfaces(a, a, opt);
    EXPECT_EQ(r.status, "OK") << to_string(t);
    EXPECT_NEAR(r.r_ab.r, 1.0, 1e-9) << to_string(t);  // a surface against itself
  }
  CompareOptions opt;
  opt.texture = TextureKind::ShapeIndex;
  const real_t T = default_smoothing_time(surface_area(a));
  const SurfaceAnalysis r = analyze_surface(a, opt, T);
  const auto path = std::filesystem::temp_directory_path() / ("cf_descriptors_" + std::to_string(::getpid()) + ".h5");
  {
    auto f = h5::File::create(path);
    h5::write_surface_analysis(f, "/A", surface_analysis_record(a, r, opt, T));
    f.commit();
  }
  const h5::SurfaceAnalysisRecord back = h5::read_surface_analysis(h5::File::open_read(path), "/A");
  std::filesystem::remove(path);
  EXPECT_EQ(back.texture, "SI");
  EXPECT_EQ(back.si, r.shape_index);
  EXPECT_EQ(back.cv, r.curvedness);
  EXPECT_EQ(back.sd, r.sulcal_depth);
  EXPECT_TRUE(back.has_wavelength);
  EXPECT_EQ(back.wavelength_status, r.wavelength.status);
  EXPECT_EQ(back.wavelength_degree, r.wavelength.degree);
  EXPECT_EQ(back.wavelength, r.wavelength.wavelength);
  EXPECT_EQ(back.wavelength_power, r.wavelength.power);
}

}  // namespace
}  // namespace cf::analysis
