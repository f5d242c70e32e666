#include "host/output/surface_analysis.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <type_traits>

#include "host/core/error.hpp"
#include "host/output/schema.hpp"

namespace cf::h5 {

namespace {

constexpr const char* kSmoothedSuffix = "_smoothed";
constexpr const char* kRefusedPrefix = "INPUT: ";
constexpr const char* kNumericalPrefix = "NUMERICAL: ";

// Row-major copy of a column-major Eigen matrix (#rows x #cols as stored in HDF5).
std::vector<double> to_rowmajor(const Eigen::MatrixXd& m) {
  std::vector<double> r(static_cast<size_t>(m.size()));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) r[static_cast<size_t>(i * m.cols() + j)] = m(i, j);
  return r;
}

template <class T>
std::array<T, 3> read3(const File& f, const std::string& p) {
  std::vector<hsize_t> d;
  std::vector<T> v;
  if constexpr (std::is_same_v<T, double>)
    v = f.read_double(p, &d);
  else
    v = f.read_int32(p, &d);
  if (d != std::vector<hsize_t>{3})
    throw DataError("h5-schema", f.path().string() + ": dataset " + p + " does not have shape [3]");
  return {v[0], v[1], v[2]};
}

}  // namespace

void write_surface_analysis(File& f, const std::string& g, const SurfaceAnalysisRecord& r) {
  const auto nv = static_cast<hsize_t>(r.a1.size());
  auto check_rows = [&](Eigen::Index rows, const char* what) {
    if (static_cast<hsize_t>(rows) != nv)
      throw std::invalid_argument("write_surface_analysis(" + f.path().string() + ", " + g + "): " + what + " has " +
                                  std::to_string(rows) + " rows for " + std::to_string(nv) + " vertices");
  };
  check_rows(r.a1_curv.size(), "a1_curv");
  check_rows(r.a2.size(), "a2");
  check_rows(r.texture_smoothed.size(), "texture_smoothed");
  check_rows(r.eigenvectors.rows(), "eigenvectors");
  if (r.sphere.rows() > 0) check_rows(r.sphere.rows(), "sphere");
  if (r.sd.size() > 0) check_rows(r.sd.size(), "sd");
  if (r.si.size() > 0) check_rows(r.si.size(), "si");
  if (r.cv.size() > 0) check_rows(r.cv.size(), "cv");

  f.create_group(g);
  f.set_attr(g, "source", r.source);
  f.set_attr(g, "status", r.status);
  f.set_attr(g, "area", r.area);
  f.set_attr(g, "volume", r.volume);
  f.set_attr(g, "hull_area", r.hull_area);
  f.set_attr(g, "gyrification_index", r.gyrification_index);
  f.set_attr(g, "degenerate_triangles", r.degenerate_triangles);
  f.set_attr(g, "clamped_triangles", r.clamped_triangles);
  f.write(g + "/textures/A1", to_std_vector(r.a1), {nv});
  f.write(g + "/textures/A1_curv", to_std_vector(r.a1_curv), {nv});
  f.write(g + "/textures/A2", to_std_vector(r.a2), {nv});
  const std::string sm = g + "/textures/" + r.texture + kSmoothedSuffix;
  f.write(sm, to_std_vector(r.texture_smoothed), {nv});
  f.set_attr(sm, "T", r.smooth_time);
  f.set_attr(sm, "steps", r.smooth_steps);
  if (r.sd.size() > 0) f.write(g + "/textures/SD", to_std_vector(r.sd), {nv});
  if (r.si.size() > 0) f.write(g + "/textures/SI", to_std_vector(r.si), {nv});
  if (r.cv.size() > 0) f.write(g + "/textures/CV", to_std_vector(r.cv), {nv});
  if (r.has_wavelength) {
    const std::string w = g + "/wavelength";
    f.write(w + "/power", to_std_vector(r.wavelength_power), {static_cast<hsize_t>(r.wavelength_power.size())});
    f.set_attr(w, "status", r.wavelength_status);
    f.set_attr(w, "degree", r.wavelength_degree);
    f.set_attr(w, "l_min", r.wavelength_l_min);
    f.set_attr(w, "l_max", r.wavelength_l_max);
    f.set_attr(w, "radius", r.wavelength_radius);
    f.set_attr(w, "wavelength", r.wavelength);
    f.set_attr(w, "band_rms", r.wavelength_band_rms);
  }
  const auto k = static_cast<hsize_t>(r.eigenvalues.size());
  const std::string e = g + "/eigen";
  f.write(e + "/values", to_std_vector(r.eigenvalues), {k});
  f.write(e + "/vectors", to_rowmajor(r.eigenvectors), {nv, k});
  f.set_attr(e, "mass", r.mass);
  f.set_attr(e, "shift", r.shift);
  f.set_attr(e, "tol", r.tol);
  f.set_attr(e, "n_requested", r.n_requested);
  f.set_attr(e, "backend", r.backend);
  f.set_attr(e, "max_residual", r.max_residual);
  f.set_attr(e, "orthonormality_error", r.orthonormality_error);
  f.set_attr(e, "lambda0_ratio", r.lambda0_ratio);
  const std::string s = g + "/sphere";
  f.write(s + "/nodal_domains", r.nodal_domains, {static_cast<hsize_t>(r.nodal_domains.size())});
  f.write(s + "/selected", std::vector<std::int32_t>(r.selected.begin(), r.selected.end()), {3});
  f.write(s + "/signs", std::vector<std::int32_t>(r.signs.begin(), r.signs.end()), {3});
  f.write(s + "/corr", std::vector<double>(r.corr.begin(), r.corr.end()), {3});
  if (r.sphere.rows() > 0)
    f.write(s + "/coords", std::vector<double>(r.sphere.data(), r.sphere.data() + r.sphere.size()), {nv, 3});
  f.set_attr(s, "status", r.sphere_status);
  f.set_attr(s, "flipped", r.flipped);
  f.set_attr(s, "flipped_area_fraction", r.flipped_area_fraction);
  f.set_attr(s, "degree", r.degree);
  f.set_attr(s, "min_spherical_area", r.min_spherical_area);
  f.set_attr(s, "max_spherical_area", r.max_spherical_area);
  f.set_attr(s, "gate_passed", static_cast<std::int64_t>(r.gate_passed));
}

SurfaceAnalysisRecord read_surface_analysis(const File& f, const std::string& g) {
  SurfaceAnalysisRecord r;
  r.source = f.attr_string(g, "source");
  r.status = f.attr_string(g, "status");
  r.area = f.attr_double(g, "area");
  r.volume = f.attr_double(g, "volume");
  r.hull_area = f.attr_double(g, "hull_area");
  r.gyrification_index = f.attr_double(g, "gyrification_index");
  r.degenerate_triangles = f.attr_int(g, "degenerate_triangles");
  r.clamped_triangles = f.attr_int(g, "clamped_triangles");
  const std::string t = g + "/textures";
  r.a1 = read_vector(f, t + "/A1");
  r.a1_curv = read_vector(f, t + "/A1_curv");
  r.a2 = read_vector(f, t + "/A2");
  const std::string suffix = kSmoothedSuffix;
  for (const std::string& name : f.list(t)) {
    if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      r.texture = name.substr(0, name.size() - suffix.size());
      break;
    }
  }
  if (r.texture.empty())
    throw DataError("h5-missing", f.path().string() + ": " + t + " holds no <texture>" + suffix + " dataset");
  const std::string sm = t + "/" + r.texture + suffix;
  r.texture_smoothed = read_vector(f, sm);
  r.smooth_time = f.attr_double(sm, "T");
  r.smooth_steps = f.attr_int(sm, "steps");
  if (f.exists(t + "/SD")) r.sd = read_vector(f, t + "/SD");
  if (f.exists(t + "/SI")) r.si = read_vector(f, t + "/SI");
  if (f.exists(t + "/CV")) r.cv = read_vector(f, t + "/CV");
  const std::string w = g + "/wavelength";
  r.has_wavelength = f.exists(w);
  if (r.has_wavelength) {
    r.wavelength_power = read_vector(f, w + "/power");
    r.wavelength_status = f.attr_string(w, "status");
    r.wavelength_degree = f.attr_int(w, "degree");
    r.wavelength_l_min = f.attr_int(w, "l_min");
    r.wavelength_l_max = f.attr_int(w, "l_max");
    r.wavelength_radius = f.attr_double(w, "radius");
    r.wavelength = f.attr_double(w, "wavelength");
    r.wavelength_band_rms = f.attr_double(w, "band_rms");
  }
  const std::string e = g + "/eigen";
  r.eigenvalues = read_vector(f, e + "/values");
  std::vector<hsize_t> d;
  std::vector<double> u = f.read_double(e + "/vectors", &d);
  if (d.size() != 2 || d[1] != static_cast<hsize_t>(r.eigenvalues.size()))
    throw DataError("h5-schema", f.path().string() + ": " + e + "/vectors does not have one column per eigenvalue");
  r.eigenvectors = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      u.data(), static_cast<Eigen::Index>(d[0]), static_cast<Eigen::Index>(d[1]));
  r.mass = f.attr_string(e, "mass");
  r.shift = f.attr_double(e, "shift");
  r.tol = f.attr_double(e, "tol");
  r.n_requested = f.attr_int(e, "n_requested");
  r.backend = f.attr_string(e, "backend");
  r.max_residual = f.attr_double(e, "max_residual");
  r.orthonormality_error = f.attr_double(e, "orthonormality_error");
  r.lambda0_ratio = f.attr_double(e, "lambda0_ratio");
  const std::string s = g + "/sphere";
  r.nodal_domains = f.read_int32(s + "/nodal_domains");
  r.selected = read3<std::int32_t>(f, s + "/selected");
  r.signs = read3<std::int32_t>(f, s + "/signs");
  r.corr = read3<double>(f, s + "/corr");
  if (f.exists(s + "/coords")) {
    std::vector<hsize_t> cd;
    std::vector<double> c = f.read_double(s + "/coords", &cd);
    if (cd.size() != 2 || cd[1] != 3)
      throw DataError("h5-schema", f.path().string() + ": " + s + "/coords is not [#V x 3]");
    r.sphere = Eigen::Map<const MatX3r>(c.data(), static_cast<Eigen::Index>(cd[0]), 3);
  }
  r.sphere_status = f.attr_string(s, "status");
  r.flipped = f.attr_int(s, "flipped");
  r.flipped_area_fraction = f.attr_double(s, "flipped_area_fraction");
  r.degree = f.attr_double(s, "degree");
  r.min_spherical_area = f.attr_double(s, "min_spherical_area");
  r.max_spherical_area = f.attr_double(s, "max_spherical_area");
  r.gate_passed = f.attr_int(s, "gate_passed") != 0;
  return r;
}

// ------------------------------------------------------------------------------ /analysis/<step>

std::string SnapshotAnalysisRecord::status() const {
  if (analysis) return analysis->status;
  return std::string(refusal_kind == RefusalKind::Numerical ? kNumericalPrefix : kRefusedPrefix) + refused;
}

std::string snapshot_analysis_group(std::int64_t step) {
  // The snapshot group's name ("/snapshots/000100") with the /analysis parent.
  const std::string snap = snapshot_group_name(step);
  return "/analysis" + snap.substr(snap.rfind('/'));
}

bool has_snapshot_analysis(const File& f, std::int64_t step) { return f.exists(snapshot_analysis_group(step)); }

std::vector<std::int64_t> list_snapshot_analyses(const File& f) {
  std::vector<std::int64_t> steps;
  if (!f.exists("/analysis")) return steps;
  for (const std::string& name : f.list("/analysis")) {
    bool digits =
        !name.empty() && std::all_of(name.begin(), name.end(), [](unsigned char ch) { return std::isdigit(ch); });
    if (digits) steps.push_back(std::stoll(name));
  }
  std::sort(steps.begin(), steps.end());
  return steps;
}

void write_snapshot_analysis(File& f, const SnapshotAnalysisRecord& r) {
  const std::string g = snapshot_analysis_group(r.step);
  if (r.analysis) {
    write_surface_analysis(f, g, *r.analysis);
    f.set_attr(g, "mapped_back", static_cast<std::int64_t>(r.mapped_back));
  } else {
    f.create_group(g);
    f.set_attr(g, "status", r.status());
  }
}

SnapshotAnalysisRecord read_snapshot_analysis(const File& f, std::int64_t step) {
  const std::string g = snapshot_analysis_group(step);
  if (!f.exists(g)) throw DataError("h5-missing", f.path().string() + ": no analysis of step " + std::to_string(step));
  SnapshotAnalysisRecord r;
  r.step = step;
  const std::string status = f.attr_string(g, "status");
  for (const auto& [prefix, kind] :
       {std::pair{kRefusedPrefix, RefusalKind::Input}, std::pair{kNumericalPrefix, RefusalKind::Numerical}})
    if (status.rfind(prefix, 0) == 0 && !f.exists(g + "/textures")) {
      r.refused = status.substr(std::string(prefix).size());
      r.refusal_kind = kind;
      return r;
    }
  r.analysis = read_surface_analysis(f, g);
  r.mapped_back = f.attr_int(g, "mapped_back") != 0;
  return r;
}

void remove_snapshot_analysis(File& f, std::int64_t step) {
  const std::string g = snapshot_analysis_group(step);
  if (H5Ldelete(f.id(), g.c_str(), H5P_DEFAULT) < 0)
    throw IoError(fmt::format("{}: cannot remove the old group {} to recompute it", f.path().string(), g));
}

std::string stale_snapshot_analysis_reason(const File& f, std::int64_t step, const std::string& texture, double T,
                                           const std::string& mass, std::int64_t eigenpairs, bool mapped_back) {
  const std::string g = snapshot_analysis_group(step);
  if (!f.has_attr(g, "status")) return "the earlier analysis recorded no status";
  const std::string status = f.attr_string(g, "status");
  if (status != "OK") return "the earlier analysis failed (" + status.substr(0, 120) + ")";
  const std::string sm = g + "/textures/" + texture + "_smoothed";
  if (!f.exists(sm)) return "the earlier analysis smoothed another texture";
  if (!f.has_attr(sm, "T") || f.attr_double(sm, "T") != T) return "the earlier analysis used another smoothing time";
  if (!f.has_attr(g + "/eigen", "mass") || f.attr_string(g + "/eigen", "mass") != mass)
    return "the earlier analysis used another mass matrix";
  if (!f.has_attr(g + "/eigen", "n_requested") || f.attr_int(g + "/eigen", "n_requested") != eigenpairs)
    return "the earlier analysis computed another number of eigenpairs";
  if (!f.has_attr(g, "mapped_back") || (f.attr_int(g, "mapped_back") != 0) != mapped_back)
    return "the earlier analysis was mapped back differently";
  if (!f.exists(g + "/wavelength") || !f.exists(g + "/textures/SI"))
    return "the earlier analysis has no fold descriptors";
  return "";
}

}  // namespace cf::h5
