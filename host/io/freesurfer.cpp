// FreeSurfer triangle surfaces and morph (curv) files; the layouts are in freesurfer.hpp.
#include "host/io/freesurfer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "host/core/atomic_file.hpp"
#include "host/io/io_detail.hpp"

namespace cf {

namespace {

constexpr unsigned char kTriangleMagic[3] = {0xFF, 0xFF, 0xFE};
constexpr unsigned char kMorphMagic[3] = {0xFF, 0xFF, 0xFF};  // also the old quad-surface magic
constexpr unsigned char kNewQuadMagic[3] = {0xFF, 0xFF, 0xFD};
constexpr std::int32_t kTagUseRealRas = 2;  // FreeSurfer TAG_OLD_USEREALRAS
constexpr std::int32_t kTagCmdline = 3;     // FreeSurfer TAG_CMDLINE
constexpr std::int32_t kTagSurfGeom = 20;   // FreeSurfer TAG_OLD_SURF_GEOM

std::uint32_t be_u32(const char* p) {
  const auto* u = reinterpret_cast<const unsigned char*>(p);
  return (std::uint32_t{u[0]} << 24) | (std::uint32_t{u[1]} << 16) | (std::uint32_t{u[2]} << 8) | std::uint32_t{u[3]};
}
std::int32_t be_i32(const char* p) { return static_cast<std::int32_t>(be_u32(p)); }
float be_f32(const char* p) {
  const std::uint32_t u = be_u32(p);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
std::uint32_t be_u24(const char* p) {
  const auto* u = reinterpret_cast<const unsigned char*>(p);
  return (std::uint32_t{u[0]} << 16) | (std::uint32_t{u[1]} << 8) | std::uint32_t{u[2]};
}
void put_u32(std::string& out, std::uint32_t v) {
  out += static_cast<char>((v >> 24) & 0xFF);
  out += static_cast<char>((v >> 16) & 0xFF);
  out += static_cast<char>((v >> 8) & 0xFF);
  out += static_cast<char>(v & 0xFF);
}
void put_i32(std::string& out, std::int32_t v) { put_u32(out, static_cast<std::uint32_t>(v)); }
void put_f32(std::string& out, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  put_u32(out, u);
}

bool starts_with(std::string_view data, const unsigned char (&magic)[3]) {
  return data.size() >= 3 && std::memcmp(data.data(), magic, 3) == 0;
}

// The first `n` bytes of a regular file (fewer when it is shorter; none when it is not a
// regular file, so that a FIFO or device is never opened here, or cannot be read).
std::string file_prefix(const std::string& path, std::size_t n) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return {};
  std::ifstream is(path, std::ios::binary);
  std::string s(n, '\0');
  if (!is) return {};
  is.read(s.data(), static_cast<std::streamsize>(n));
  s.resize(static_cast<std::size_t>(is.gcount()));
  return s;
}

std::string fs_trim(std::string_view s) {
  const std::size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
  return a == std::string_view::npos ? std::string() : std::string(s.substr(a, b - a + 1));
}

std::string base_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

// The volume geometry text lines, from `pos` (right after the tag ints).
FreeSurferVolumeGeometry parse_volume_geometry(std::string_view data, std::size_t pos, const std::string& path) {
  FreeSurferVolumeGeometry g;
  static constexpr const char* kKeys[] = {"valid", "filename", "volume", "voxelsize", "xras", "yras", "zras", "cras"};
  for (const char* key : kKeys) {
    if (pos >= data.size()) {
      throw_data_error("truncated", path, 0,
                       std::string("the volume geometry after the faces ends before its '") + key +
                           " = ...' line; the file is truncated");
    }
    std::size_t nl = data.find('\n', pos);
    if (nl == std::string_view::npos) nl = data.size();
    const std::string_view line = data.substr(pos, nl - pos);
    pos = nl + 1;
    const std::size_t eq = line.find('=');
    if (eq == std::string_view::npos || fs_trim(line.substr(0, eq)) != key) {
      throw_data_error("bad-format", path, 0,
                       std::string("volume geometry after the faces: expected the line '") + key + " = ...', found " +
                           io_detail::printable(line));
    }
    const std::string_view value = line.substr(eq + 1);
    const std::string k = key;
    if (k == "valid") {
      g.valid = fs_trim(value);
      continue;
    }
    if (k == "filename") {
      g.filename = fs_trim(value);
      continue;
    }
    io_detail::TokenReader tr(value, path, 0, 0);
    std::string_view tok;
    std::array<double, 3> v{};
    int n = 0;
    while (tr.next(tok)) {
      if (n == 3) {
        throw_data_error("bad-format", path, 0,
                         "volume geometry line '" + k + "' has more than 3 numbers: " + io_detail::printable(line));
      }
      const std::string what = "volume geometry '" + k + "' value";
      if (k == "volume") {
        v[static_cast<std::size_t>(n)] = static_cast<double>(io_detail::parse_int(tok, path, 0, what));
      } else {
        v[static_cast<std::size_t>(n)] = io_detail::parse_double(tok, path, 0, what);
        if (!std::isfinite(v[static_cast<std::size_t>(n)])) {
          throw_data_error("nan-value", path, 0,
                           "volume geometry '" + k + "' has the non-finite value " + io_detail::printable(tok) +
                               "; every entry must be finite");
        }
      }
      ++n;
    }
    if (n != 3) {
      throw_data_error("bad-format", path, 0,
                       "volume geometry line '" + k + "' has " + std::to_string(n) +
                           " numbers; expected 3: " + io_detail::printable(line));
    }
    if (k == "volume")
      for (std::size_t i = 0; i < 3; ++i) g.volume[i] = static_cast<long long>(v[i]);
    else if (k == "voxelsize")
      g.voxelsize = v;
    else if (k == "xras")
      g.xras = v;
    else if (k == "yras")
      g.yras = v;
    else if (k == "zras")
      g.zras = v;
    else
      g.cras = v;
  }
  return g;
}

// The bytes after the last face: nothing, or FreeSurfer tags (use-real-RAS, the volume
// geometry, command lines). Anything else means the counts are wrong.
void read_tail(std::string_view data, std::size_t pos, const std::string& path, SurfaceMetadata* meta) {
  std::vector<std::int32_t> head;
  while (pos < data.size()) {
    const std::size_t left = data.size() - pos;
    const std::int32_t tag = left >= 4 ? be_i32(data.data() + pos) : -1;
    if (tag == kTagUseRealRas && left >= 8) {
      head = {tag, be_i32(data.data() + pos + 4)};
      pos += 8;
      continue;
    }
    if (tag == kTagSurfGeom) {
      head.push_back(tag);
      FreeSurferVolumeGeometry g = parse_volume_geometry(data, pos + 4, path);
      g.head = head;
      if (meta) meta->volume_geometry = std::move(g);
      return;  // further tags (command lines, ...) are not needed
    }
    if (tag == kTagCmdline) return;
    throw_data_error("trailing-garbage", path, 0,
                     std::to_string(left) +
                         " bytes after the last face that are not a FreeSurfer tag (volume "
                         "geometry, tag 20); the vertex or face count is wrong or the file is "
                         "corrupt");
  }
}

}  // namespace

FreeSurferFileKind freesurfer_file_kind(const std::string& path) {
  const std::string head = file_prefix(path, 3);
  if (starts_with(head, kTriangleMagic)) return FreeSurferFileKind::TriangleSurface;
  if (starts_with(head, kNewQuadMagic)) return FreeSurferFileKind::QuadSurface;
  if (starts_with(head, kMorphMagic)) return FreeSurferFileKind::Morph;
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && head.size() == 3 && size >= 6 && size == 6 + 2ull * be_u24(head.data()))
    return FreeSurferFileKind::OldMorph;
  return FreeSurferFileKind::None;
}

void freesurfer_name_metadata(const std::string& path, SurfaceMetadata& meta) {
  const std::string n = io_detail::to_lower(base_name(path));
  if (n.rfind("lh.", 0) == 0) meta.structure_primary = "CortexLeft";
  if (n.rfind("rh.", 0) == 0) meta.structure_primary = "CortexRight";
  if (n.find("pial") != std::string::npos)
    meta.structure_secondary = "Pial";
  else if (n.find("white") != std::string::npos)
    meta.structure_secondary = "GrayWhite";
  else if (n.find("midthickness") != std::string::npos || n.find("graymid") != std::string::npos)
    meta.structure_secondary = "MidThickness";
  if (n.find("sphere") != std::string::npos)
    meta.geometric_type = "Spherical";
  else if (n.find("very_inflated") != std::string::npos || n.find("veryinflated") != std::string::npos)
    meta.geometric_type = "VeryInflated";
  else if (n.find("inflated") != std::string::npos)
    meta.geometric_type = "Inflated";
  else
    meta.geometric_type = "Anatomical";
}

SurfaceMesh read_freesurfer_surface(const std::string& path, SurfaceMetadata* meta) {
  const std::string data = io_detail::read_whole_file(path);
  if (data.empty()) throw_data_error("empty", path, 0, "the file is empty; expected a FreeSurfer surface");
  if (starts_with(data, kMorphMagic)) {
    throw_data_error("unsupported", path, 0,
                     "a FreeSurfer morph (curv) file of per-vertex values (magic 0xFFFFFF), not a triangle surface; "
                     "give the surface (lh.pial, lh.white, ...) and this file as its texture");
  }
  if (starts_with(data, kNewQuadMagic)) {
    throw_data_error("unsupported", path, 0,
                     "a FreeSurfer quadrangle surface (magic 0xFFFFFD); convert it to triangles first (mris_convert "
                     "in.quad out.surf, or nibabel read_geometry + write_geometry)");
  }
  if (!starts_with(data, kTriangleMagic)) {
    throw_data_error("bad-format", path, 0,
                     "does not start with the FreeSurfer triangle-surface magic number 0xFFFFFE; is this a "
                     "FreeSurfer surface?");
  }
  const std::size_t nl = data.find('\n', 3);
  if (nl == std::string::npos) {
    throw_data_error("truncated", path, 0,
                     "the creation line after the magic number has no end ('\\n'); the file is truncated or not a "
                     "FreeSurfer surface");
  }
  SurfaceMetadata local;
  SurfaceMetadata& m = meta ? *meta : local;
  m = SurfaceMetadata{};
  m.format = SurfaceFormat::FreeSurfer;
  m.create_stamp = data.substr(3, nl - 3);
  std::size_t pos = nl + 1;
  if (pos < data.size() && data[pos] == '\n') ++pos;  // the empty line after the creation line
  if (data.size() - pos < 8) {
    throw_data_error("truncated", path, 0, "the file ends before the vertex and face counts (2 big-endian int32)");
  }
  const long long nv = be_i32(data.data() + pos), nf = be_i32(data.data() + pos + 4);
  pos += 8;
  io_detail::check_count(nv, path, 0, "vertex count", SIZE_MAX, 0);
  io_detail::check_count(nf, path, 0, "face count", SIZE_MAX, 0);
  const unsigned long long need = 12ull * static_cast<unsigned long long>(nv + nf);
  if (need > data.size() - pos) {
    throw_data_error("truncated", path, 0,
                     fmt::format("{} vertices and {} faces need {} bytes after the header, but the file has only {}; "
                                 "it is truncated or the counts are wrong",
                                 nv, nf, need, data.size() - pos));
  }
  SurfaceMesh s;
  s.source = path;
  s.V.resize(static_cast<Eigen::Index>(nv), 3);
  for (long long i = 0; i < nv; ++i, pos += 12) {
    for (int k = 0; k < 3; ++k) {
      const float x = be_f32(data.data() + pos + 4 * static_cast<std::size_t>(k));
      if (!std::isfinite(x)) {
        throw_data_error(
            "nan-coordinate", path, 0,
            "vertex " + std::to_string(i) + " (0-based) has a non-finite coordinate; every coordinate must be finite");
      }
      s.V(static_cast<Eigen::Index>(i), k) = x;
    }
  }
  s.F.resize(static_cast<Eigen::Index>(nf), 3);
  for (long long f = 0; f < nf; ++f, pos += 12) {
    for (int k = 0; k < 3; ++k) {
      const std::int32_t v = be_i32(data.data() + pos + 4 * static_cast<std::size_t>(k));
      if (v < 0 || v >= nv) {
        throw_data_error("index-range", path, 0,
                         "triangle " + std::to_string(f) + " (0-based) refers to vertex " + std::to_string(v) +
                             " but vertex indices run from 0 to " + std::to_string(nv - 1) +
                             " (0-based); the file is corrupt");
      }
      s.F(static_cast<Eigen::Index>(f), k) = static_cast<index_t>(v);
    }
  }
  read_tail(data, pos, path, &m);
  io_detail::check_surface_read(s, path);
  freesurfer_name_metadata(path, m);
  return s;
}

void write_freesurfer_surface(const SurfaceMesh& s, const std::string& path, const FreeSurferVolumeGeometry* geometry,
                              const std::string& create_stamp) {
  if (create_stamp.find('\n') != std::string::npos) {
    throw UsageError(path + ": the FreeSurfer creation line must be one line (it holds a '\\n')");
  }
  const long long nv = s.num_vertices(), nf = s.num_faces();
  if (nv > std::numeric_limits<std::int32_t>::max() || nf > std::numeric_limits<std::int32_t>::max()) {
    throw UsageError(path + ": too many vertices or faces for a FreeSurfer surface (int32 counts)");
  }
  std::string out(reinterpret_cast<const char*>(kTriangleMagic), 3);
  out += (create_stamp.empty() ? std::string("created by cortexfold") : create_stamp) + "\n\n";
  put_i32(out, static_cast<std::int32_t>(nv));
  put_i32(out, static_cast<std::int32_t>(nf));
  out.reserve(out.size() + 12 * static_cast<std::size_t>(nv + nf) + 512);
  for (index_t i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) {
      const auto x = static_cast<float>(s.V(i, k));
      if (!std::isfinite(x)) {
        throw UsageError(path + ": vertex " + std::to_string(i) + " has a coordinate that is not a finite float32");
      }
      put_f32(out, x);
    }
  for (index_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const index_t v = s.F(f, k);
      if (v < 0 || v >= nv) {
        throw UsageError(path + ": triangle " + std::to_string(f) + " refers to vertex " + std::to_string(v) + " of " +
                         std::to_string(nv));
      }
      put_i32(out, static_cast<std::int32_t>(v));
    }
  if (geometry) {
    const auto& h = geometry->head;
    const bool ok = (h.size() == 1 && h[0] == kTagSurfGeom) ||
                    (h.size() == 3 && h[0] == kTagUseRealRas && (h[1] == 0 || h[1] == 1) && h[2] == kTagSurfGeom);
    if (!ok) throw UsageError(path + ": FreeSurfer volume geometry head must be {20} or {2, 0|1, 20}");
    for (const std::int32_t t : h) put_i32(out, t);
    if (geometry->valid.find('\n') != std::string::npos || geometry->filename.find('\n') != std::string::npos) {
      throw UsageError(path + ": FreeSurfer volume geometry 'valid' and 'filename' must be one line each");
    }
    // nibabel's _serialize_volume_info layout: the vector keys left-aligned in 6 columns.
    out += "valid = " + geometry->valid + "\n";
    out += "filename = " + geometry->filename + "\n";
    out += fmt::format("volume = {:d} {:d} {:d}\n", geometry->volume[0], geometry->volume[1], geometry->volume[2]);
    const std::pair<const char*, const std::array<double, 3>*> vecs[] = {{"voxelsize", &geometry->voxelsize},
                                                                         {"xras", &geometry->xras},
                                                                         {"yras", &geometry->yras},
                                                                         {"zras", &geometry->zras},
                                                                         {"cras", &geometry->cras}};
    for (const auto& [k, v] : vecs) {
      if (!std::isfinite((*v)[0]) || !std::isfinite((*v)[1]) || !std::isfinite((*v)[2])) {
        throw UsageError(path + ": FreeSurfer volume geometry '" + k + "' has a non-finite value");
      }
      out += fmt::format("{:6s} = {:.10g} {:.10g} {:.10g}\n", k, (*v)[0], (*v)[1], (*v)[2]);
    }
  }
  write_file_atomically(path,
                        [&](std::ostream& os) { os.write(out.data(), static_cast<std::streamsize>(out.size())); });
}

FreeSurferMorph read_freesurfer_morph(const std::string& path) {
  const std::string data = io_detail::read_whole_file(path);
  if (data.empty()) throw_data_error("empty", path, 0, "the file is empty; expected a FreeSurfer morph (curv) file");
  if (starts_with(data, kTriangleMagic)) {
    throw_data_error("bad-format", path, 0,
                     "a FreeSurfer surface (magic 0xFFFFFE), not a morph file of per-vertex values");
  }
  FreeSurferMorph m;
  std::size_t pos = 0;
  long long nv = 0;
  if (starts_with(data, kMorphMagic)) {
    if (data.size() < 15) {
      throw_data_error("truncated", path, 0,
                       "the file ends inside the 15-byte header (magic, vertex count, face count, values per vertex)");
    }
    nv = be_i32(data.data() + 3);
    m.faces = be_i32(data.data() + 7);
    const std::int32_t per_vertex = be_i32(data.data() + 11);
    io_detail::check_count(nv, path, 0, "vertex count", SIZE_MAX, 0);
    io_detail::check_count(m.faces, path, 0, "face count", SIZE_MAX, 0);
    if (per_vertex != 1) {
      throw_data_error("unsupported", path, 0,
                       "the header says " + std::to_string(per_vertex) +
                           " values per vertex; only morph files of 1 value per vertex (curv, thickness, sulc, area) "
                           "are supported");
    }
    const unsigned long long want = 15 + 4ull * static_cast<unsigned long long>(nv);
    if (want != data.size()) {
      throw_data_error(want > data.size() ? "truncated" : "trailing-garbage", path, 0,
                       fmt::format("the header declares {} values = {} bytes with the header, but the file has {} "
                                   "bytes; it is {} or the vertex count is wrong",
                                   nv, want, data.size(), want > data.size() ? "truncated" : "longer than that"));
    }
    pos = 15;
  } else {
    if (data.size() >= 6) {
      nv = be_u24(data.data());
      m.faces = be_u24(data.data() + 3);
    }
    if (data.size() < 6 || 6 + 2ull * static_cast<unsigned long long>(nv) != data.size()) {
      throw_data_error("bad-format", path, 0,
                       fmt::format("does not start with the FreeSurfer morph magic 0xFFFFFF, and its {} bytes do not "
                                   "fit the old curv format either (6 + 2 x #V); is this a FreeSurfer curv/thickness/"
                                   "sulc file?",
                                   data.size()));
    }
    m.old_format = true;
    pos = 6;
  }
  m.values.resize(static_cast<std::size_t>(nv));
  for (std::size_t i = 0; i < m.values.size(); ++i) {
    double v;
    if (m.old_format) {
      const auto* u = reinterpret_cast<const unsigned char*>(data.data() + pos + 2 * i);
      v = static_cast<std::int16_t>(static_cast<std::uint16_t>((u[0] << 8) | u[1])) / 100.0;
    } else {
      v = be_f32(data.data() + pos + 4 * i);
    }
    if (!std::isfinite(v)) {
      throw_data_error("nan-value", path, 0,
                       "the value of vertex " + std::to_string(i) + " (0-based) is not finite; every value must be");
    }
    m.values[i] = v;
  }
  return m;
}

SurfaceTexture read_freesurfer_texture(const std::string& morph_path, const SurfaceMesh& surface) {
  FreeSurferMorph m = read_freesurfer_morph(morph_path);
  if (static_cast<long long>(m.values.size()) != surface.num_vertices()) {
    throw_data_error("count-mismatch", morph_path, 0,
                     fmt::format("holds {} values but the surface {} has {} vertices; the morph file belongs to "
                                 "another surface (another subject or hemisphere?)",
                                 m.values.size(), surface.source.empty() ? std::string("given") : surface.source,
                                 surface.num_vertices()));
  }
  std::string name = base_name(morph_path);
  const std::string low = io_detail::to_lower(name);
  if ((low.rfind("lh.", 0) == 0 || low.rfind("rh.", 0) == 0) && name.size() > 3) name = name.substr(3);
  return SurfaceTexture{name, std::move(m.values)};
}

void write_freesurfer_morph(const std::vector<double>& values, const std::string& path, long long faces) {
  if (values.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()) || faces < 0 ||
      faces > std::numeric_limits<std::int32_t>::max()) {
    throw UsageError(path + ": vertex or face count out of the int32 range of a FreeSurfer morph file");
  }
  std::string out(reinterpret_cast<const char*>(kMorphMagic), 3);
  put_i32(out, static_cast<std::int32_t>(values.size()));
  put_i32(out, static_cast<std::int32_t>(faces));
  put_i32(out, 1);
  out.reserve(out.size() + 4 * values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto v = static_cast<float>(values[i]);
    if (!std::isfinite(v)) {
      throw UsageError(path + ": value " + std::to_string(i) +
                       " is not a finite float32; a FreeSurfer morph file is read back only with finite values");
    }
    put_f32(out, v);
  }
  write_file_atomically(path,
                        [&](std::ostream& os) { os.write(out.data(), static_cast<std::streamsize>(out.size())); });
}

}  // namespace cf
