// Surface readers/writers: OFF, STL (ASCII + binary), PLY (ASCII + binary), dispatch
// (GIFTI lives in gifti.cpp, FreeSurfer in freesurfer.cpp).
#include "host/io/surface_io.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <string>

#include "host/core/atomic_file.hpp"
#include "host/core/input_file.hpp"
#include "host/io/freesurfer.hpp"
#include "host/io/io_detail.hpp"
#include "host/io/mesh_io.hpp"
#include "host/io/surface_formats.hpp"
#include "host/mesh/coordinate_range.hpp"

namespace cf {

using io_detail::ends_with_ci;
using io_detail::LineReader;
using io_detail::parse_coordinate;
using io_detail::parse_count;
using io_detail::parse_int;

SurfaceFormat detect_surface_format(const std::string& path) {
  if (ends_with_ci(path, ".stl")) return SurfaceFormat::Stl;
  // By content first: a FreeSurfer surface has any name (lh.pial, lh.white.orig, ...).
  const FreeSurferFileKind fs = freesurfer_file_kind(path);
  if (fs == FreeSurferFileKind::TriangleSurface || fs == FreeSurferFileKind::QuadSurface) {
    return SurfaceFormat::FreeSurfer;  // the reader says why a quadrangle surface is refused
  }
  if (ends_with_ci(path, ".off")) return SurfaceFormat::Off;
  if (ends_with_ci(path, ".ply")) return SurfaceFormat::Ply;
  if (ends_with_ci(path, ".gii")) return SurfaceFormat::Gifti;
  if (ends_with_ci(path, ".mesh") || ends_with_ci(path, ".msh") || ends_with_ci(path, ".vtu")) {
    return SurfaceFormat::VolumeMesh;
  }
  if (fs == FreeSurferFileKind::Morph || fs == FreeSurferFileKind::OldMorph) {
    throw_data_error("unsupported", path, 0,
                     "a FreeSurfer morph (curv) file of per-vertex values (magic 0xFFFFFF), not a surface; give the "
                     "surface (lh.pial, lh.white, ...) instead");
  }
  throw_data_error("unsupported", path, 0,
                   "unknown surface format: the extension is not .off, .stl, .ply, .gii (.surf.gii) or a tet mesh "
                   "(.mesh/.msh/.vtu) whose boundary is taken, and the file does not start with the FreeSurfer "
                   "surface magic number 0xFFFFFE");
}

void io_detail::check_surface_read(const SurfaceMesh& s, const std::string& path, std::string_view faces_word) {
  if (s.num_vertices() == 0 || s.num_faces() == 0) {
    throw_data_error("empty", path, 0,
                     "the surface has " + std::to_string(s.num_vertices()) + " vertices and " +
                         std::to_string(s.num_faces()) + " " + std::string(faces_word) +
                         "; nothing to describe, analyse or mesh (a closed surface needs at least 4 vertices and 4 "
                         "triangles): check the export");
  }
  if (const auto issue = find_coordinate_range_issue(s.V)) {
    throw_data_error("coordinate-range", path, 0,
                     "vertex " + std::to_string(issue->row) + " (0-based) " +
                         describe_coordinate_range_issue(*issue, "vertex " + std::to_string(issue->row2)));
  }
}

namespace {

// ------------------------------------------------------------------------------- OFF
SurfaceMesh read_off(const std::string& path) {
  const std::string file = io_detail::read_whole_file(path);
  LineReader lr(io_detail::line_text(file, path), path, '#');
  if (!lr.next_line()) throw_data_error("empty", path, 1, "the file is empty; expected 'OFF'");
  std::vector<std::string_view> counts;
  if (lr.tokens()[0] != "OFF") {
    const bool variant = lr.tokens()[0].size() <= 8 && lr.tokens()[0].find("OFF") != std::string_view::npos;
    throw_data_error(variant ? "unsupported" : "bad-format", path, lr.line(),
                     variant ? "OFF variant '" + std::string(lr.tokens()[0]) +
                                   "' is not supported; write plain 'OFF' (positions only)"
                             : std::string("expected the keyword 'OFF' first; is this an OFF file?"));
  }
  counts.assign(lr.tokens().begin() + 1, lr.tokens().end());
  if (counts.empty()) {
    if (!lr.next_line()) throw_data_error("truncated", path, lr.line(), "file ends before the counts line");
    counts = lr.tokens();
  }
  if (counts.size() != 3 && counts.size() != 2) {
    throw_data_error("bad-format", path, lr.line(),
                     "expected the counts 'vertices faces edges', found " + std::to_string(counts.size()) + " values");
  }
  const long cl = lr.line();
  const long long nv = parse_count(counts[0], path, cl, "vertex count", lr.remaining_bytes(), 6);
  const long long nf = parse_count(counts[1], path, cl, "face count", lr.remaining_bytes(), 8);
  if (nv * 6 + nf * 8 > static_cast<long long>(lr.remaining_bytes())) {
    throw_data_error("truncated", path, cl,
                     std::to_string(nv) + " vertices and " + std::to_string(nf) +
                         " faces cannot fit in the rest of the file; it is truncated or the counts are wrong");
  }
  if (counts.size() == 3) (void)parse_int(counts[2], path, cl, "edge count");
  SurfaceMesh s;
  s.source = path;
  s.V.resize(static_cast<Eigen::Index>(nv), 3);
  for (long long i = 0; i < nv; ++i) {
    if (!lr.next_line()) {
      throw_data_error("truncated", path, lr.line(),
                       "file ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
    }
    if (lr.tokens().size() != 3) {
      throw_data_error("count-mismatch", path, lr.line(),
                       "expected 3 coordinates for vertex " + std::to_string(i) + " (0-based) of " +
                           std::to_string(nv) + ", found " + std::to_string(lr.tokens().size()) +
                           " values; the vertex count on line " + std::to_string(cl) + " may be wrong");
    }
    for (int k = 0; k < 3; ++k) {
      s.V(static_cast<Eigen::Index>(i), k) = parse_coordinate(lr.tokens()[static_cast<std::size_t>(k)], path, lr.line(),
                                                              "coordinate of vertex " + std::to_string(i));
    }
  }
  s.F.resize(static_cast<Eigen::Index>(nf), 3);
  for (long long f = 0; f < nf; ++f) {
    if (!lr.next_line()) {
      throw_data_error("truncated", path, lr.line(),
                       "file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    }
    const auto& t = lr.tokens();
    const long long n = parse_int(t[0], path, lr.line(), "face vertex count");
    if (n != 3) {
      throw_data_error(n > 3 ? "unsupported" : "bad-format", path, lr.line(),
                       "face " + std::to_string(f) + " has " + std::to_string(n) +
                           " vertices; only triangles are supported (triangulate the surface first)");
    }
    // 3 indices, optionally followed by a colour (3 or 4 numbers).
    if (t.size() != 4 && t.size() != 7 && t.size() != 8) {
      throw_data_error(t.size() < 4 ? "bad-format" : "count-mismatch", path, lr.line(),
                       "face " + std::to_string(f) + " line has " + std::to_string(t.size()) +
                           " values; expected '3 i j k' (optionally followed by a colour)");
    }
    for (int k = 0; k < 3; ++k) {
      const long long v = parse_int(t[static_cast<std::size_t>(k + 1)], path, lr.line(), "vertex index");
      if (v < 0 || v >= nv) {
        throw_data_error("index-range", path, lr.line(),
                         "face " + std::to_string(f) + " refers to vertex " + std::to_string(v) +
                             " but vertex indices run from 0 to " + std::to_string(nv - 1) +
                             " (0-based); fix the face list");
      }
      s.F(static_cast<Eigen::Index>(f), k) = static_cast<index_t>(v);
    }
  }
  if (lr.next_line()) {
    throw_data_error(
        "trailing-garbage", path, lr.line(),
        "unexpected content after the last of the " + std::to_string(nf) + " faces; remove it or fix the counts");
  }
  io_detail::check_surface_read(s, path, "faces");
  return s;
}

void write_off(const SurfaceMesh& s, const std::string& path) {
  std::string out = "OFF\n" + std::to_string(s.num_vertices()) + " " + std::to_string(s.num_faces()) + " 0\n";
  for (index_t i = 0; i < s.num_vertices(); ++i) {
    for (int k = 0; k < 3; ++k) {
      io_detail::append_g17(out, s.V(i, k));
      out += k < 2 ? ' ' : '\n';
    }
  }
  for (index_t f = 0; f < s.num_faces(); ++f) {
    out += "3 " + std::to_string(s.F(f, 0)) + " " + std::to_string(s.F(f, 1)) + " " + std::to_string(s.F(f, 2)) + "\n";
  }
  write_file_atomically(path,
                        [&](std::ostream& os) { os.write(out.data(), static_cast<std::streamsize>(out.size())); });
}

// ------------------------------------------------------------------------------- STL
// Welds corners with exactly equal positions (operator== on doubles, so -0 == +0); vertex ids
// follow the first appearance of each position. O(C log C) for C = 3 #F corners.
SurfaceMesh weld_corners(const std::vector<std::array<double, 3>>& corners, const std::string& path) {
  const std::size_t nc = corners.size();
  std::vector<std::size_t> order(nc);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (corners[a] != corners[b]) return corners[a] < corners[b];
    return a < b;
  });
  std::vector<std::size_t> rep(nc);  // first corner with the same position
  for (std::size_t k = 0; k < nc; ++k) {
    const std::size_t c = order[k];
    rep[c] = (k > 0 && corners[order[k - 1]] == corners[c]) ? rep[order[k - 1]] : c;
  }
  std::vector<index_t> vid(nc, kInvalidIndex);
  index_t nv = 0;
  for (std::size_t c = 0; c < nc; ++c)
    if (rep[c] == c) vid[c] = nv++;
  SurfaceMesh s;
  s.source = path;
  s.V.resize(nv, 3);
  s.F.resize(static_cast<Eigen::Index>(nc / 3), 3);
  for (std::size_t c = 0; c < nc; ++c) {
    const index_t v = vid[rep[c]];
    if (rep[c] == c)
      for (int k = 0; k < 3; ++k) s.V(v, k) = corners[c][static_cast<std::size_t>(k)];
    s.F(static_cast<Eigen::Index>(c / 3), static_cast<Eigen::Index>(c % 3)) = v;
  }
  return s;
}

SurfaceMesh read_stl(const std::string& path) {
  const std::string data = io_detail::read_whole_file(path);
  if (data.empty()) throw_data_error("empty", path, 1, "the file is empty");
  std::vector<std::array<double, 3>> corners;
  const std::string_view text = io_detail::strip_bom(data);
  std::size_t first = text.find_first_not_of(" \t\r\n");
  bool ascii_header = first != std::string::npos && text.compare(first, 5, "solid") == 0;
  // Binary STL headers may start with "solid" too: a file that holds a NUL or another control
  // byte (never in an ASCII STL) is binary, whatever its first word; the size formula
  // 84 + 50 n then decides between a valid and a truncated file.
  const bool binary_bytes = std::any_of(data.begin(), data.end(), [](char ch) {
    const auto u = static_cast<unsigned char>(ch);
    return u < 32 && u != '\t' && u != '\n' && u != '\r' && u != '\v' && u != '\f';
  });
  const bool solid_header = ascii_header;
  if (binary_bytes) ascii_header = false;
  if (data.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, data.data() + 80, 4);
    if (84 + 50ull * n == data.size()) {
      corners.reserve(3ull * n);
      for (std::uint32_t f = 0; f < n; ++f) {
        const char* rec = data.data() + 84 + 50ull * f;
        for (int c = 0; c < 3; ++c) {
          std::array<double, 3> p{};
          for (int k = 0; k < 3; ++k) {
            float x;
            std::memcpy(&x, rec + 12 + 12 * c + 4 * k, 4);
            if (!std::isfinite(x)) {
              throw_data_error("nan-coordinate", path, 0,
                               "triangle " + std::to_string(f) +
                                   " (0-based) of the binary STL has a non-finite "
                                   "coordinate; every coordinate must be finite");
            }
            p[static_cast<std::size_t>(k)] = x;
          }
          corners.push_back(p);
        }
      }
      SurfaceMesh s = weld_corners(corners, path);
      io_detail::check_surface_read(s, path, "facets");
      return s;
    }
    if (!ascii_header) {
      throw_data_error(84 + 50ull * n > data.size() ? "truncated" : "trailing-garbage", path, 0,
                       std::string(solid_header ? "binary STL (its header starts with 'solid', but the file holds "
                                                  "binary bytes): the "
                                                : "binary STL ") +
                           "header declares " + std::to_string(n) + " triangles = " + std::to_string(84 + 50ull * n) +
                           " bytes, but the file has " + std::to_string(data.size()) +
                           " bytes; the file is truncated or corrupt");
    }
  }
  if (!ascii_header) {
    throw_data_error(
        "bad-format", path, 0,
        "neither an ASCII STL (starting with 'solid') nor a binary STL (at least 84 bytes); is this an STL file?");
  }
  LineReader lr(io_detail::line_text(data, path), path);
  lr.next_line();  // "solid [name]"
  enum { kFacet, kLoop, kVertex, kEndLoop, kEndFacet } state = kFacet;
  int nvert = 0;
  bool ended = false;
  while (lr.next_line()) {
    const auto& t = lr.tokens();
    const std::string kw = io_detail::to_lower(t[0]);
    auto bad = [&](const char* expected) {
      throw_data_error("bad-format", path, lr.line(),
                       "expected '" + std::string(expected) + "', found " + io_detail::printable(lr.raw_line()));
    };
    if (ended) {
      throw_data_error("trailing-garbage", path, lr.line(), "content after 'endsolid'; remove it");
    }
    switch (state) {
      case kFacet:
        if (kw == "endsolid") {
          ended = true;
          break;
        }
        if (kw != "facet" || t.size() != 5 || t[1] != "normal") bad("facet normal nx ny nz");
        for (int k = 0; k < 3; ++k)
          (void)io_detail::parse_double(t[static_cast<std::size_t>(k + 2)], path, lr.line(), "facet normal");
        state = kLoop;
        break;
      case kLoop:
        if (kw != "outer" || t.size() != 2 || t[1] != "loop") bad("outer loop");
        state = kVertex;
        nvert = 0;
        break;
      case kVertex: {
        if (kw != "vertex" || t.size() != 4) {
          if (kw == "endloop") {
            throw_data_error("count-mismatch", path, lr.line(),
                             "facet has " + std::to_string(nvert) + " vertices; STL facets need exactly 3");
          }
          bad("vertex x y z");
        }
        std::array<double, 3> p{};
        for (int k = 0; k < 3; ++k)
          p[static_cast<std::size_t>(k)] =
              parse_coordinate(t[static_cast<std::size_t>(k + 1)], path, lr.line(), "vertex coordinate");
        corners.push_back(p);
        if (++nvert == 3) state = kEndLoop;
        break;
      }
      case kEndLoop:
        if (kw != "endloop") {
          if (kw == "vertex") {
            throw_data_error("count-mismatch", path, lr.line(),
                             "facet has more than 3 vertices; STL facets need exactly 3");
          }
          bad("endloop");
        }
        state = kEndFacet;
        break;
      case kEndFacet:
        if (kw != "endfacet") bad("endfacet");
        state = kFacet;
        break;
    }
  }
  if (!ended) {
    throw_data_error("truncated", path, lr.line(), "file ends before 'endsolid' (inside or after a facet)");
  }
  io_detail::check_count(static_cast<long long>(corners.size() / 3), path, lr.line(), "facet count", SIZE_MAX, 0);
  SurfaceMesh s = weld_corners(corners, path);
  io_detail::check_surface_read(s, path, "facets");
  return s;
}

void write_stl(const SurfaceMesh& s, const std::string& path) {
  std::string out(84 + 50ull * static_cast<std::size_t>(s.num_faces()), '\0');
  // The 80-byte header must not start with "solid" (readers would take it for ASCII).
  const char header[] = "binary STL written by cortexfold";
  std::memset(out.data(), ' ', 80);
  std::memcpy(out.data(), header, sizeof header - 1);
  const auto n = static_cast<std::uint32_t>(s.num_faces());
  std::memcpy(out.data() + 80, &n, 4);
  for (index_t f = 0; f < s.num_faces(); ++f) {
    char* rec = out.data() + 84 + 50ull * static_cast<std::size_t>(f);
    const Eigen::Vector3d a = s.V.row(s.F(f, 0)).transpose(), b = s.V.row(s.F(f, 1)).transpose(),
                          c = s.V.row(s.F(f, 2)).transpose();
    Eigen::Vector3d nrm = (b - a).cross(c - a);
    if (nrm.norm() > 0) nrm.normalize();
    float v[12];
    for (int k = 0; k < 3; ++k) {
      v[k] = static_cast<float>(nrm[k]);
      v[3 + k] = static_cast<float>(a[k]);
      v[6 + k] = static_cast<float>(b[k]);
      v[9 + k] = static_cast<float>(c[k]);
    }
    std::memcpy(rec, v, 48);  // attribute byte count (2 bytes) stays 0
  }
  write_file_atomically(path,
                        [&](std::ostream& os) { os.write(out.data(), static_cast<std::streamsize>(out.size())); });
}

// ------------------------------------------------------------------------------- PLY
struct PlyProperty {
  std::string name;
  bool is_list = false;
  io_detail::Scalar type{}, count_type{};
};
struct PlyElement {
  std::string name;
  long long count = 0;
  long line = 0;
  std::vector<PlyProperty> props;
};

bool ply_type(std::string_view t, io_detail::Scalar& s) {
  using io_detail::Scalar;
  static const std::pair<const char*, Scalar> kNames[] = {
      {"char", Scalar::I8},   {"uchar", Scalar::U8},   {"short", Scalar::I16},   {"ushort", Scalar::U16},
      {"int", Scalar::I32},   {"uint", Scalar::U32},   {"float", Scalar::F32},   {"double", Scalar::F64},
      {"int8", Scalar::I8},   {"uint8", Scalar::U8},   {"int16", Scalar::I16},   {"uint16", Scalar::U16},
      {"int32", Scalar::I32}, {"uint32", Scalar::U32}, {"float32", Scalar::F32}, {"float64", Scalar::F64}};
  for (const auto& [n, v] : kNames)
    if (t == n) {
      s = v;
      return true;
    }
  return false;
}

// Reads values one by one from either the ASCII token stream or the binary payload.
class PlyBody {
 public:
  PlyBody(const std::string& file, std::string_view body, long first_line, int format)
      : file_(file), body_(body), tr_(body, file, 0, first_line), format_(format) {}
  double real(io_detail::Scalar s, const char* what) {
    if (format_ == 0) {
      std::string_view tok;
      if (!tr_.next(tok))
        throw_data_error("truncated", file_, tr_.position_line(),
                         std::string("file ends where ") + what + " was expected");
      return io_detail::parse_double(tok, file_, tr_.line(), what);
    }
    const char* p = take(io_detail::scalar_size(s), what);
    return io_detail::scalar_as_double(p, 0, s, format_ == 2);
  }
  long long integer(io_detail::Scalar s, const char* what) {
    if (format_ == 0) {
      std::string_view tok;
      if (!tr_.next(tok))
        throw_data_error("truncated", file_, tr_.position_line(),
                         std::string("file ends where ") + what + " was expected");
      return io_detail::parse_int(tok, file_, tr_.line(), what);
    }
    const char* p = take(io_detail::scalar_size(s), what);
    return io_detail::scalar_as_int(p, 0, s, format_ == 2);
  }
  long line() const { return format_ == 0 ? tr_.line() : 0; }
  bool at_end() {
    if (format_ == 0) {
      std::string_view tok;
      return !tr_.next(tok);
    }
    return pos_ == body_.size();
  }
  long end_line() const { return format_ == 0 ? tr_.line() : 0; }
  std::size_t remaining() const { return format_ == 0 ? tr_.remaining_bytes() : body_.size() - pos_; }

 private:
  const char* take(std::size_t n, const char* what) {
    if (pos_ + n > body_.size()) {
      throw_data_error("truncated", file_, 0, std::string("binary PLY data ends where ") + what + " was expected");
    }
    const char* p = body_.data() + pos_;
    pos_ += n;
    return p;
  }
  const std::string& file_;
  std::string_view body_;
  io_detail::TokenReader tr_;
  int format_;  // 0 ascii, 1 binary little endian, 2 binary big endian
  std::size_t pos_ = 0;
};

SurfaceMesh read_ply_impl(const std::string& path, std::vector<SurfaceTexture>* textures) {
  const std::string file = io_detail::read_whole_file(path);
  if (file.empty()) throw_data_error("empty", path, 1, "the file is empty; expected 'ply'");
  const std::string_view data = io_detail::line_text(file, path);
  // Header: text lines up to "end_header".
  LineReader lr(data, path);
  lr.next_line();
  if (lr.tokens().size() != 1 || lr.tokens()[0] != "ply") {
    throw_data_error("bad-format", path, 1, "expected 'ply' on the first line; is this a PLY file?");
  }
  int format = -1;
  std::vector<PlyElement> elems;
  std::size_t body_start = std::string::npos;
  long body_line = 0;
  while (lr.next_line()) {
    const auto& t = lr.tokens();
    if (t[0] == "end_header") {
      body_start = data.size() - lr.remaining_bytes();
      body_line = lr.line() + 1;
      break;
    }
    if (t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "format") {
      if (t.size() != 3) throw_data_error("bad-format", path, lr.line(), "malformed 'format' line");
      if (t[1] == "ascii")
        format = 0;
      else if (t[1] == "binary_little_endian")
        format = 1;
      else if (t[1] == "binary_big_endian")
        format = 2;
      else
        throw_data_error("unsupported", path, lr.line(), "unknown PLY format '" + std::string(t[1]) + "'");
    } else if (t[0] == "element") {
      if (t.size() != 3) throw_data_error("bad-format", path, lr.line(), "malformed 'element' line");
      PlyElement e;
      e.name = std::string(t[1]);
      e.line = lr.line();
      e.count = parse_count(t[2], path, lr.line(), "element '" + e.name + "' count", lr.remaining_bytes(), 1);
      elems.push_back(e);
    } else if (t[0] == "property") {
      if (elems.empty()) throw_data_error("bad-format", path, lr.line(), "'property' before any 'element'");
      PlyProperty p;
      if (t.size() == 5 && t[1] == "list") {
        p.is_list = true;
        if (!ply_type(t[2], p.count_type) || !ply_type(t[3], p.type)) {
          throw_data_error("bad-format", path, lr.line(), "unknown type in list property '" + std::string(t[4]) + "'");
        }
        p.name = std::string(t[4]);
      } else if (t.size() == 3) {
        if (!ply_type(t[1], p.type))
          throw_data_error("bad-format", path, lr.line(), "unknown property type '" + std::string(t[1]) + "'");
        p.name = std::string(t[2]);
      } else {
        throw_data_error("bad-format", path, lr.line(), "malformed 'property' line");
      }
      elems.back().props.push_back(p);
    } else {
      throw_data_error("bad-format", path, lr.line(), "unknown PLY header keyword '" + std::string(t[0]) + "'");
    }
  }
  if (body_start == std::string::npos) throw_data_error("truncated", path, lr.line(), "the header has no 'end_header'");
  if (format < 0) throw_data_error("bad-format", path, lr.line(), "the header has no 'format' line");
  PlyBody body(path, data.substr(body_start), body_line, format);

  SurfaceMesh s;
  s.source = path;
  bool have_v = false, have_f = false;
  for (const PlyElement& e : elems) {
    // Each element needs at least 1 byte (binary: its fixed part) per instance.
    std::size_t min_bytes = 0;
    for (const auto& p : e.props)
      min_bytes += p.is_list ? io_detail::scalar_size(p.count_type) : io_detail::scalar_size(p.type);
    io_detail::check_count(e.count, path, e.line, "element '" + e.name + "' count", body.remaining(),
                           format == 0 ? std::max<std::size_t>(1, 2 * e.props.size()) : min_bytes);
    if (e.name == "vertex") {
      have_v = true;
      int ix = -1, iy = -1, iz = -1;
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        if (e.props[k].is_list) continue;
        if (e.props[k].name == "x") ix = static_cast<int>(k);
        if (e.props[k].name == "y") iy = static_cast<int>(k);
        if (e.props[k].name == "z") iz = static_cast<int>(k);
      }
      if (ix < 0 || iy < 0 || iz < 0) {
        throw_data_error("bad-format", path, e.line, "element 'vertex' lacks scalar properties x, y and z");
      }
      s.V.resize(static_cast<Eigen::Index>(e.count), 3);
      std::vector<std::size_t> extra;
      for (std::size_t k = 0; k < e.props.size(); ++k)
        if (!e.props[k].is_list && static_cast<int>(k) != ix && static_cast<int>(k) != iy && static_cast<int>(k) != iz)
          extra.push_back(k);
      if (textures) {
        textures->clear();
        for (std::size_t k : extra)
          textures->push_back({e.props[k].name, std::vector<double>(static_cast<std::size_t>(e.count))});
      }
      for (long long i = 0; i < e.count; ++i) {
        std::size_t ei = 0;
        for (std::size_t k = 0; k < e.props.size(); ++k) {
          const PlyProperty& p = e.props[k];
          if (p.is_list) {
            const long long n = body.integer(p.count_type, "list length");
            for (long long j = 0; j < n; ++j) (void)body.real(p.type, "list value");
            continue;
          }
          const double v = body.real(p.type, "vertex property");
          const int ki = static_cast<int>(k);
          if (ki == ix || ki == iy || ki == iz) {
            if (!std::isfinite(v)) {
              throw_data_error("nan-coordinate", path, body.line(),
                               "vertex " + std::to_string(i) +
                                   " (0-based) has a non-finite coordinate; every "
                                   "coordinate must be finite");
            }
            s.V(static_cast<Eigen::Index>(i), ki == ix ? 0 : ki == iy ? 1 : 2) = v;
          } else {
            if (textures) (*textures)[ei].values[static_cast<std::size_t>(i)] = v;
            ++ei;
          }
        }
      }
    } else if (e.name == "face") {
      if (!have_v) throw_data_error("bad-format", path, e.line, "element 'face' before element 'vertex'");
      have_f = true;
      int il = -1;
      for (std::size_t k = 0; k < e.props.size(); ++k)
        if (e.props[k].is_list && (e.props[k].name == "vertex_indices" || e.props[k].name == "vertex_index"))
          il = static_cast<int>(k);
      if (il < 0) throw_data_error("bad-format", path, e.line, "element 'face' lacks a list property vertex_indices");
      s.F.resize(static_cast<Eigen::Index>(e.count), 3);
      const long long nv = s.V.rows();
      for (long long f = 0; f < e.count; ++f) {
        for (std::size_t k = 0; k < e.props.size(); ++k) {
          const PlyProperty& p = e.props[k];
          if (!p.is_list) {
            (void)body.real(p.type, "face property");
            continue;
          }
          const long long n = body.integer(p.count_type, "face vertex count");
          if (static_cast<int>(k) != il) {
            for (long long j = 0; j < n; ++j) (void)body.real(p.type, "list value");
            continue;
          }
          if (n != 3) {
            throw_data_error(n > 3 ? "unsupported" : "bad-format", path, body.line(),
                             "face " + std::to_string(f) + " has " + std::to_string(n) +
                                 " vertices; only triangles are supported (triangulate first)");
          }
          for (int j = 0; j < 3; ++j) {
            const long long v = body.integer(p.type, "vertex index");
            if (v < 0 || v >= nv) {
              throw_data_error("index-range", path, body.line(),
                               "face " + std::to_string(f) + " refers to vertex " + std::to_string(v) +
                                   " but vertex indices run from 0 to " + std::to_string(nv - 1) + " (0-based)");
            }
            s.F(static_cast<Eigen::Index>(f), j) = static_cast<index_t>(v);
          }
        }
      }
    } else {
      for (long long i = 0; i < e.count; ++i)
        for (const auto& p : e.props) {
          const long long n = p.is_list ? body.integer(p.count_type, "list length") : 1;
          for (long long j = 0; j < n; ++j) (void)body.real(p.type, "property value");
        }
    }
  }
  if (!have_v || !have_f)
    throw_data_error("bad-format", path, 0, "the header declares no 'vertex' and 'face' elements");
  if (!body.at_end()) {
    throw_data_error("trailing-garbage", path, body.end_line(),
                     "data after the last declared element; remove it or fix the counts");
  }
  io_detail::check_surface_read(s, path, "faces");
  return s;
}

void write_ply(const SurfaceMesh& s, const std::string& path, const std::vector<SurfaceTexture>& textures) {
  const auto nv = static_cast<std::size_t>(s.num_vertices());
  for (const auto& t : textures) {
    if (t.values.size() != nv) {
      throw UsageError(path + ": texture '" + t.name + "' has " + std::to_string(t.values.size()) +
                       " values but the surface has " + std::to_string(nv) + " vertices");
    }
    if (t.name.empty() || t.name.find_first_of(" \t\r\n") != std::string::npos || t.name == "x" || t.name == "y" ||
        t.name == "z") {
      throw UsageError(path + ": texture name '" + t.name +
                       "' is not a valid PLY property name (non-empty, no spaces, not x/y/z)");
    }
  }
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment written by cortexfold\nelement vertex " +
                    std::to_string(nv) + "\nproperty double x\nproperty double y\nproperty double z\n";
  for (const auto& t : textures) out += "property double " + t.name + "\n";
  out += "element face " + std::to_string(s.num_faces()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  const std::size_t head = out.size();
  out.resize(head + nv * 8 * (3 + textures.size()) + static_cast<std::size_t>(s.num_faces()) * 13);
  char* p = out.data() + head;
  for (std::size_t i = 0; i < nv; ++i) {
    for (int k = 0; k < 3; ++k, p += 8) {
      const double x = s.V(static_cast<Eigen::Index>(i), k);
      std::memcpy(p, &x, 8);
    }
    for (const auto& t : textures) {
      std::memcpy(p, &t.values[i], 8);
      p += 8;
    }
  }
  for (index_t f = 0; f < s.num_faces(); ++f) {
    *p++ = 3;
    for (int k = 0; k < 3; ++k, p += 4) {
      const std::int32_t v = s.F(f, k);
      std::memcpy(p, &v, 4);
    }
  }
  write_file_atomically(path,
                        [&](std::ostream& os) { os.write(out.data(), static_cast<std::streamsize>(out.size())); });
}

}  // namespace

SurfaceMesh read_ply(const std::string& path, std::vector<SurfaceTexture>* vertex_properties) {
  return read_ply_impl(path, vertex_properties);
}

SurfaceMesh read_surface(const std::string& path, SurfaceFormat fmt) { return read_surface(path, nullptr, fmt); }

SurfaceMesh read_surface(const std::string& path, SurfaceMetadata* meta, SurfaceFormat fmt) {
  check_input_file(path, "surface file");  // before the extension: "/dev/zero is a character device"
  if (fmt == SurfaceFormat::Auto) fmt = detect_surface_format(path);
  if (meta) {
    *meta = SurfaceMetadata{};
    meta->format = fmt;
  }
  switch (fmt) {
    case SurfaceFormat::Off:
      return read_off(path);
    case SurfaceFormat::Stl:
      return read_stl(path);
    case SurfaceFormat::Ply:
      return read_ply_impl(path, nullptr);
    case SurfaceFormat::Gifti:
      return read_gifti_surface(path, meta);
    case SurfaceFormat::FreeSurfer:
      return read_freesurfer_surface(path, meta);
    case SurfaceFormat::VolumeMesh: {
      SurfaceMesh s = extract_surface(load_tet_mesh(path)).surface;
      s.source = path;
      return s;
    }
    case SurfaceFormat::Auto:
      break;
  }
  throw_data_error("unsupported", path, 0, "no reader for this surface format");
}

void write_surface(const SurfaceMesh& s, const std::string& path, const std::vector<SurfaceTexture>& textures) {
  if (ends_with_ci(path, ".ply")) {
    write_ply(s, path, textures);
    return;
  }
  if (!textures.empty()) {
    throw UsageError(path +
                     ": per-vertex textures can be stored only in .ply; for GIFTI use write_gifti_textures "
                     "(.shape.gii)");
  }
  if (ends_with_ci(path, ".off"))
    write_off(s, path);
  else if (ends_with_ci(path, ".stl"))
    write_stl(s, path);
  else if (ends_with_ci(path, ".gii"))
    write_gifti_surface(s, path, GiftiPrecision::Float32);
  else
    throw UsageError(path + ": unknown surface output extension; use .off, .stl, .ply or .surf.gii");
}

}  // namespace cf
