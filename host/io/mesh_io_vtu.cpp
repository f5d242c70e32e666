// VTK XML UnstructuredGrid (.vtu) reader and writers (tet mesh, triangle surface: vtu.hpp). The XML is scanned by the
// minimal hand-written scanner in io_detail (no XML library is in the dependency list). Reader: one <Piece>; DataArray
// format="ascii" or "binary" (inline base64, no compressor, header_type UInt32 or UInt64, either byte order);
// format="appended" and compressed files are "unsupported". Cell type 10 (tet) becomes a tet, 5 (triangle) a listed
// triangle; other 0D-2D cells are ignored; other 3D cells are "unsupported". A CellData Int array named "domain"
// becomes tet_domain.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "host/core/atomic_file.hpp"
#include "host/io/export.hpp"
#include "host/io/io_detail.hpp"
#include "host/io/vtu.hpp"
#include "host/mesh/surface_mesh.hpp"

namespace cf::io_detail {

namespace {

bool parse_scalar_name(const std::string& t, Scalar& s) {
  static const std::pair<const char*, Scalar> kNames[] = {
      {"Int8", Scalar::I8},     {"UInt8", Scalar::U8},    {"Int16", Scalar::I16}, {"UInt16", Scalar::U16},
      {"Int32", Scalar::I32},   {"UInt32", Scalar::U32},  {"Int64", Scalar::I64}, {"UInt64", Scalar::U64},
      {"Float32", Scalar::F32}, {"Float64", Scalar::F64}, {"Char", Scalar::I8},   {"UChar", Scalar::U8},
      {"Short", Scalar::I16},   {"UShort", Scalar::U16},  {"Int", Scalar::I32},   {"UInt", Scalar::U32},
      {"Long", Scalar::I64},    {"ULong", Scalar::U64},   {"Float", Scalar::F32}, {"Double", Scalar::F64}};
  for (const auto& [n, v] : kNames)
    if (t == n) {
      s = v;
      return true;
    }
  return false;
}

struct VtuCtx {
  const std::string& file;
  bool big_endian = false;
  bool header64 = false;
};

// Values of one DataArray as doubles and as integers, with the line of each ASCII value
// (binary: the line of the DataArray element).
struct ArrayValues {
  std::vector<double> f;
  std::vector<long long> i;
  std::vector<long> line;
};

ArrayValues read_data_array(const XmlElement& da, std::size_t expected, bool as_int, bool finite_coords,
                            const VtuCtx& ctx, const char* what) {
  const std::string* type = da.attr("type");
  const std::string* format = da.attr("format");
  Scalar s{};
  if (!type || !parse_scalar_name(*type, s)) {
    throw_data_error(
        "bad-format", ctx.file, da.line,
        std::string(what) + ": DataArray has no or an unknown type attribute ('" + (type ? *type : "") + "')");
  }
  const std::string fmt = format ? *format : "ascii";
  ArrayValues out;
  // Reserve no more than the text can hold (>= 1 character per value in any encoding), so a
  // header claiming huge counts cannot make us allocate beyond the file's size.
  const std::size_t cap = std::min(expected, da.text.size() + 1);
  if (as_int)
    out.i.reserve(cap);
  else
    out.f.reserve(cap);
  if (fmt == "ascii") {
    TokenReader tr(da.text, ctx.file, 0, da.text_line);
    std::string_view tok;
    out.line.reserve(cap);
    while (tr.next(tok)) {
      if (out.line.size() == expected) {
        throw_data_error("count-mismatch", ctx.file, tr.line(),
                         std::string(what) + ": more than the " + std::to_string(expected) +
                             " values the Piece attributes imply; fix NumberOfPoints/NumberOfCells or the array");
      }
      if (as_int) {
        out.i.push_back(parse_int(tok, ctx.file, tr.line(), what));
      } else {
        out.f.push_back(finite_coords ? parse_coordinate(tok, ctx.file, tr.line(), what)
                                      : parse_double(tok, ctx.file, tr.line(), what));
      }
      out.line.push_back(tr.line());
    }
    if (out.line.size() != expected) {
      throw_data_error("count-mismatch", ctx.file, da.line,
                       std::string(what) + ": " + std::to_string(out.line.size()) + " values, expected " +
                           std::to_string(expected) + "; the array is truncated or the counts are wrong");
    }
    return out;
  }
  if (fmt == "appended") {
    throw_data_error("unsupported", ctx.file, da.line,
                     std::string(what) +
                         ": format=\"appended\" is not supported; re-save the .vtu with inline "
                         "ascii or binary data arrays (ParaView: Data Mode Ascii or Binary, no "
                         "appended data)");
  }
  if (fmt != "binary") {
    throw_data_error("bad-format", ctx.file, da.line, std::string(what) + ": unknown DataArray format '" + fmt + "'");
  }
  // Inline base64: [header][data], header = byte count (UInt32 or UInt64). Writers encode the
  // header and the data either as one base64 stream (VTK) or as two (meshio); the first
  // ceil(h/3)*4 characters end in '=' padding only in the second case.
  const std::size_t h = ctx.header64 ? 8 : 4;
  std::string compact;
  compact.reserve(da.text.size());
  long cur_line = da.text_line;
  for (char c : da.text) {
    if (c == '\n') ++cur_line;
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '/' || c == '=')) {
      throw_data_error("bad-format", ctx.file, cur_line,
                       std::string(what) + ": invalid base64 character; the array is corrupt (re-export the file)");
    }
    compact += c;
  }
  const std::size_t hchars = (h + 2) / 3 * 4;
  std::string header, payload;
  if (compact.size() >= hchars && compact[hchars - 1] == '=') {
    // Padded first group: either a separately encoded header (exactly h bytes), or a whole
    // one-stream array that ends there (e.g. a 1-byte UInt8 array: 5 bytes with a 4-byte
    // header); bytes beyond h belong to the data in both cases.
    const std::string first = base64_decode(std::string_view(compact).substr(0, hchars), ctx.file, da.text_line);
    header = first.substr(0, std::min(h, first.size()));
    payload = (first.size() > h ? first.substr(h) : std::string()) +
              base64_decode(std::string_view(compact).substr(hchars), ctx.file, da.text_line);
  } else {
    std::string all = base64_decode(compact, ctx.file, da.text_line);
    if (all.size() < h) {
      throw_data_error("truncated", ctx.file, da.line, std::string(what) + ": binary data shorter than its header");
    }
    header = all.substr(0, h);
    payload = all.substr(h);
  }
  if (header.size() < h)
    throw_data_error("truncated", ctx.file, da.line, std::string(what) + ": missing binary header");
  const long long nbytes = scalar_as_int(header.data(), 0, ctx.header64 ? Scalar::U64 : Scalar::U32, ctx.big_endian);
  const std::size_t want = expected * scalar_size(s);
  if (nbytes < 0 || static_cast<std::size_t>(nbytes) != want || payload.size() < want) {
    throw_data_error("count-mismatch", ctx.file, da.line,
                     std::string(what) + ": binary block holds " + std::to_string(nbytes) + " bytes (" +
                         std::to_string(payload.size()) + " decoded), expected " + std::to_string(want) + " (" +
                         std::to_string(expected) + " values of " + *type + ")");
  }
  for (std::size_t k = 0; k < expected; ++k) {
    if (as_int) {
      out.i.push_back(scalar_as_int(payload.data(), k, s, ctx.big_endian));
    } else {
      const double v = scalar_as_double(payload.data(), k, s, ctx.big_endian);
      if (finite_coords && !std::isfinite(v)) {
        throw_data_error(
            "nan-coordinate", ctx.file, da.line,
            std::string(what) + ": value " + std::to_string(k) + " is not finite; every coordinate must be finite");
      }
      out.f.push_back(v);
    }
  }
  out.line.assign(expected, da.line);
  return out;
}

const XmlElement* find_named(const XmlElement* parent, const char* name) {
  if (!parent) return nullptr;
  for (const auto* da : parent->children_named("DataArray")) {
    const std::string* n = da->attr("Name");
    if (n && *n == name) return da;
  }
  return nullptr;
}

}  // namespace

TetMesh parse_vtu(std::string_view data, const std::string& file, MeshSourceInfo& info) {
  const XmlElement root = parse_xml(data, file);
  if (root.name != "VTKFile") {
    throw_data_error("bad-format", file, root.line, "root element is <" + root.name + ">, expected <VTKFile>");
  }
  const std::string* type = root.attr("type");
  if (!type || *type != "UnstructuredGrid") {
    throw_data_error("unsupported", file, root.line,
                     "VTKFile type '" + (type ? *type : std::string()) +
                         "' is not supported; only UnstructuredGrid (.vtu) holds a tet mesh");
  }
  if (root.attr("compressor")) {
    throw_data_error("unsupported", file, root.line,
                     "compressed .vtu (compressor=\"" + *root.attr("compressor") +
                         "\") is not supported; re-save without compression");
  }
  VtuCtx ctx{file};
  if (const std::string* bo = root.attr("byte_order")) ctx.big_endian = *bo == "BigEndian";
  if (const std::string* ht = root.attr("header_type")) {
    if (*ht == "UInt64")
      ctx.header64 = true;
    else if (*ht != "UInt32")
      throw_data_error("bad-format", file, root.line, "unknown header_type '" + *ht + "'");
  }
  const XmlElement* grid = root.child("UnstructuredGrid");
  if (!grid) throw_data_error("bad-format", file, root.line, "no <UnstructuredGrid> element");
  const auto pieces = grid->children_named("Piece");
  if (pieces.size() != 1) {
    throw_data_error(pieces.empty() ? "bad-format" : "unsupported", file, grid->line,
                     std::to_string(pieces.size()) + " <Piece> elements; exactly one is supported (merge the pieces)");
  }
  const XmlElement& piece = *pieces[0];
  const std::string* np = piece.attr("NumberOfPoints");
  const std::string* nc = piece.attr("NumberOfCells");
  if (!np || !nc) throw_data_error("bad-format", file, piece.line, "<Piece> lacks NumberOfPoints or NumberOfCells");
  const long long npts = parse_count(*np, file, piece.line, "NumberOfPoints", data.size(), 1);
  const long long ncells = parse_count(*nc, file, piece.line, "NumberOfCells", data.size(), 1);
  const XmlElement* points = piece.child("Points");
  const XmlElement* cells = piece.child("Cells");
  if (!points || !points->child("DataArray")) throw_data_error("bad-format", file, piece.line, "no <Points> DataArray");
  if (!cells) throw_data_error("bad-format", file, piece.line, "no <Cells> element");
  const XmlElement& pda = *points->child("DataArray");
  if (const std::string* nco = pda.attr("NumberOfComponents"); nco && *nco != "3") {
    throw_data_error("bad-format", file, pda.line, "Points have NumberOfComponents=" + *nco + ", expected 3");
  }
  const ArrayValues P = read_data_array(pda, static_cast<std::size_t>(npts) * 3, false, true, ctx, "Points");
  const XmlElement* conn = find_named(cells, "connectivity");
  const XmlElement* offs = find_named(cells, "offsets");
  const XmlElement* types = find_named(cells, "types");
  if (!conn || !offs || !types) {
    throw_data_error("bad-format", file, cells->line, "<Cells> needs DataArrays named connectivity, offsets and types");
  }
  const ArrayValues O = read_data_array(*offs, static_cast<std::size_t>(ncells), true, false, ctx, "offsets");
  const ArrayValues Ty = read_data_array(*types, static_cast<std::size_t>(ncells), true, false, ctx, "types");
  const long long nconn = ncells > 0 ? O.i.back() : 0;
  if (nconn < 0 || nconn > 64 * (ncells + 1) || static_cast<std::size_t>(nconn) > data.size()) {
    throw_data_error("bad-format", file, offs->line, "the last offset " + std::to_string(nconn) + " is implausible");
  }
  const ArrayValues C = read_data_array(*conn, static_cast<std::size_t>(nconn), true, false, ctx, "connectivity");
  const XmlElement* dom_el = find_named(piece.child("CellData"), "domain");
  ArrayValues D;
  if (dom_el) D = read_data_array(*dom_el, static_cast<std::size_t>(ncells), true, false, ctx, "domain");

  TetMesh m;
  m.source = file;
  m.nodes.resize(static_cast<Eigen::Index>(npts), 3);
  for (long long i = 0; i < npts; ++i)
    for (int k = 0; k < 3; ++k) m.nodes(static_cast<Eigen::Index>(i), k) = P.f[static_cast<std::size_t>(3 * i + k)];
  info.node_line.assign(static_cast<std::size_t>(npts), 0);
  for (long long i = 0; i < npts; ++i)
    info.node_line[static_cast<std::size_t>(i)] = P.line[static_cast<std::size_t>(3 * i)];
  std::vector<std::array<index_t, 4>> tets;
  std::vector<std::array<index_t, 3>> tris;
  long long start = 0;
  for (long long c = 0; c < ncells; ++c) {
    const long long end = O.i[static_cast<std::size_t>(c)];
    const long long t = Ty.i[static_cast<std::size_t>(c)];
    // Line of the cell's first connectivity value (ASCII), else of its offset.
    const long line =
        end > start && start < nconn ? C.line[static_cast<std::size_t>(start)] : O.line[static_cast<std::size_t>(c)];
    if (end < start || end > nconn) {
      throw_data_error(
          "bad-format", file, line,
          "offsets are not non-decreasing at cell " + std::to_string(c + 1) + "; the Cells arrays are corrupt");
    }
    const long long n = end - start;
    auto node = [&](long long k) -> index_t {
      const long long v = C.i[static_cast<std::size_t>(start + k)];
      if (v < 0 || v >= npts) {
        throw_data_error("index-range", file, C.line[static_cast<std::size_t>(start + k)],
                         "cell " + std::to_string(c + 1) + " refers to point " + std::to_string(v) +
                             " but point ids run from 0 to " + std::to_string(npts - 1) +
                             " (0-based); fix the connectivity");
      }
      return static_cast<index_t>(v);
    };
    if (t == 10 || t == 5) {
      const long long want = t == 10 ? 4 : 3;
      if (n != want) {
        throw_data_error("count-mismatch", file, line,
                         "cell " + std::to_string(c + 1) + " of type " + std::to_string(t) + " has " +
                             std::to_string(n) + " points, expected " + std::to_string(want));
      }
      if (t == 10) {
        tets.push_back({node(0), node(1), node(2), node(3)});
        m.tet_domain.push_back(dom_el ? static_cast<int>(D.i[static_cast<std::size_t>(c)]) : 1);
        info.tet_line.push_back(C.line[static_cast<std::size_t>(start)]);
        info.tet_tag.push_back(c + 1);
      } else {
        tris.push_back({node(0), node(1), node(2)});
      }
    } else if (t == 11 || t == 12 || t == 13 || t == 14 || t == 24 || t == 25 || t == 26 || t == 29 || t == 42) {
      throw_data_error("unsupported", file, line,
                       "cell " + std::to_string(c + 1) + " has VTK type " + std::to_string(t) +
                           " (a 3D cell other than the linear tet, type 10); cortexfold needs a pure linear-tet mesh");
    } else if (t < 1 || t > 80) {
      throw_data_error("bad-format", file, line,
                       "cell " + std::to_string(c + 1) + " has unknown VTK type " + std::to_string(t));
    }
    start = end;
  }
  m.tets.resize(static_cast<Eigen::Index>(tets.size()), 4);
  for (std::size_t e = 0; e < tets.size(); ++e)
    for (int k = 0; k < 4; ++k) m.tets(static_cast<Eigen::Index>(e), k) = tets[e][static_cast<std::size_t>(k)];
  m.file_triangles = drop_interface_triangles(m.tets, tris);
  m.reset_input_ids();
  return m;
}

}  // namespace cf::io_detail

namespace cf {

namespace {

void check_field(const MeshField& f, Eigen::Index rows, const char* where_) {
  if ((f.components != 1 && f.components != 3) ||
      f.data.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(f.components)) {
    throw UsageError(std::string(where_) + " field '" + f.name + "' has " + std::to_string(f.data.size()) +
                     " values with " + std::to_string(f.components) + " components; expected " + std::to_string(rows) +
                     " rows of 1 or 3 components");
  }
}

template <class T>
void append_array(std::string& out, const char* type, const std::string& name, int ncomp, const std::vector<T>& v,
                  VtuEncoding enc, std::size_t per_line) {
  out += "        <DataArray type=\"";
  out += type;
  out += "\"";
  if (!name.empty()) out += " Name=\"" + io_detail::xml_escape(name) + "\"";
  if (ncomp != 1) out += " NumberOfComponents=\"" + std::to_string(ncomp) + "\"";
  out += enc == VtuEncoding::Ascii ? " format=\"ascii\">\n" : " format=\"binary\">\n";
  if (enc == VtuEncoding::Ascii) {
    std::size_t col = 0;
    for (const T& x : v) {
      if constexpr (std::is_floating_point_v<T>)
        io_detail::append_g17(out, x);
      else
        out += std::to_string(static_cast<long long>(x));
      out += (++col % per_line == 0) ? '\n' : ' ';
    }
    if (!v.empty() && out.back() == ' ') out.back() = '\n';
  } else {
    const std::uint64_t nbytes = v.size() * sizeof(T);
    out += io_detail::base64_encode(&nbytes, sizeof nbytes);
    out += io_detail::base64_encode(v.data(), nbytes);
    out += '\n';
  }
  out += "        </DataArray>\n";
}

}  // namespace

void write_vtu(const TetMesh& mesh, const std::string& path, VtuEncoding enc, const std::vector<MeshField>& point_data,
               const std::vector<MeshField>& cell_data) {
  for (const auto& f : point_data) check_field(f, mesh.nodes.rows(), "point");
  for (const auto& f : cell_data) check_field(f, mesh.tets.rows(), "cell");
  const auto nn = static_cast<std::size_t>(mesh.num_nodes());
  const auto nt = static_cast<std::size_t>(mesh.num_tets());
  std::string out;
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  out += "  <UnstructuredGrid>\n";
  out += "    <Piece NumberOfPoints=\"" + std::to_string(nn) + "\" NumberOfCells=\"" + std::to_string(nt) + "\">\n";
  out += "      <Points>\n";
  {
    std::vector<double> xyz(nn * 3);
    for (std::size_t i = 0; i < nn; ++i)
      for (int k = 0; k < 3; ++k)
        xyz[3 * i + static_cast<std::size_t>(k)] = mesh.nodes(static_cast<Eigen::Index>(i), k);
    append_array(out, "Float64", "Points", 3, xyz, enc, 3);
  }
  out += "      </Points>\n      <Cells>\n";
  {
    std::vector<std::int32_t> conn(nt * 4);
    std::vector<std::int64_t> offs(nt);
    std::vector<std::uint8_t> types(nt, 10);
    for (std::size_t e = 0; e < nt; ++e) {
      for (int k = 0; k < 4; ++k)
        conn[4 * e + static_cast<std::size_t>(k)] = mesh.tets(static_cast<Eigen::Index>(e), k);
      offs[e] = static_cast<std::int64_t>(4 * (e + 1));
    }
    append_array(out, "Int32", "connectivity", 1, conn, enc, 4);
    append_array(out, "Int64", "offsets", 1, offs, enc, 8);
    append_array(out, "UInt8", "types", 1, types, enc, 16);
  }
  out += "      </Cells>\n";
  if (!point_data.empty()) {
    out += "      <PointData>\n";
    for (const auto& f : point_data)
      append_array(out, "Float64", f.name, f.components, f.data, enc,
                   static_cast<std::size_t>(f.components == 3 ? 3 : 6));
    out += "      </PointData>\n";
  }
  const bool user_domain =
      std::any_of(cell_data.begin(), cell_data.end(), [](const MeshField& f) { return f.name == "domain"; });
  out += "      <CellData>\n";
  if (!user_domain) {
    std::vector<std::int32_t> dom(nt, 1);
    for (std::size_t e = 0; e < nt && e < mesh.tet_domain.size(); ++e) dom[e] = mesh.tet_domain[e];
    append_array(out, "Int32", "domain", 1, dom, enc, 16);
  }
  for (const auto& f : cell_data)
    append_array(out, "Float64", f.name, f.components, f.data, enc,
                 static_cast<std::size_t>(f.components == 3 ? 3 : 6));
  out += "      </CellData>\n";
  out += "    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  write_file_atomically(path,
                        [&](std::ostream& os) { os.write(out.data(), static_cast<std::streamsize>(out.size())); });
}

void write_surface_vtu(const SurfaceMesh& s, const std::string& path,
                       const std::vector<std::pair<std::string, Eigen::VectorXd>>& scalars,
                       const std::vector<std::pair<std::string, MatX3r>>& vectors) {
  write_file_atomically(path, [&](std::ostream& o) {
    const Eigen::Index nv = s.V.rows(), nf = s.F.rows();
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << nv << "\" NumberOfCells=\"" << nf << "\">\n";
    o << "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (Eigen::Index i = 0; i < nv; ++i)
      o << fmt::format("{:.17g} {:.17g} {:.17g}\n", s.V(i, 0), s.V(i, 1), s.V(i, 2));
    o << "</DataArray></Points>\n<Cells>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
    for (Eigen::Index f = 0; f < nf; ++f) o << s.F(f, 0) << ' ' << s.F(f, 1) << ' ' << s.F(f, 2) << '\n';
    o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (Eigen::Index f = 0; f < nf; ++f) o << 3 * (f + 1) << '\n';
    o << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (Eigen::Index f = 0; f < nf; ++f) o << "5\n";
    o << "</DataArray>\n</Cells>\n<PointData>\n";
    for (const auto& [name, v] : scalars) {
      if (v.size() != nv) continue;
      o << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
      for (Eigen::Index i = 0; i < nv; ++i) o << fmt::format("{:.17g}\n", v[i]);
      o << "</DataArray>\n";
    }
    for (const auto& [name, m] : vectors) {
      if (m.rows() != nv) continue;
      o << "<DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
      for (Eigen::Index i = 0; i < nv; ++i) o << fmt::format("{:.17g} {:.17g} {:.17g}\n", m(i, 0), m(i, 1), m(i, 2));
      o << "</DataArray>\n";
    }
    o << "</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  });
}

void write_surface_vtu_binary(const SurfaceMesh& s, const std::string& path,
                              const std::vector<SurfaceTexture>& textures,
                              const std::vector<std::pair<std::string, MatX3r>>& vectors) {
  const auto nv = static_cast<std::size_t>(s.V.rows());
  const auto nf = static_cast<std::size_t>(s.F.rows());
  for (const auto& t : textures)
    if (t.values.size() != nv)
      throw std::invalid_argument(path + ": texture '" + t.name + "' has " + std::to_string(t.values.size()) +
                                  " values for " + std::to_string(nv) + " vertices");
  for (const auto& [name, m] : vectors)
    if (static_cast<std::size_t>(m.rows()) != nv)
      throw std::invalid_argument(path + ": vector field '" + name + "' has " + std::to_string(m.rows()) +
                                  " rows for " + std::to_string(nv) + " vertices");
  const auto rows3 = [](const auto& m) {
    std::vector<double> v(static_cast<std::size_t>(m.rows()) * 3);
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      for (int k = 0; k < 3; ++k) v[3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(k)] = m(i, k);
    return v;
  };
  std::string out;
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  out += "  <UnstructuredGrid>\n";
  out += "    <Piece NumberOfPoints=\"" + std::to_string(nv) + "\" NumberOfCells=\"" + std::to_string(nf) + "\">\n";
  out += "      <Points>\n";
  append_array(out, "Float64", "Points", 3, rows3(s.V), VtuEncoding::Base64, 3);
  out += "      </Points>\n      <Cells>\n";
  std::vector<std::int32_t> conn(nf * 3);
  std::vector<std::int64_t> offs(nf);
  std::vector<std::uint8_t> types(nf, 5);
  for (std::size_t f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) conn[3 * f + static_cast<std::size_t>(k)] = s.F(static_cast<Eigen::Index>(f), k);
    offs[f] = static_cast<std::int64_t>(3 * (f + 1));
  }
  append_array(out, "Int32", "connectivity", 1, conn, VtuEncoding::Base64, 3);
  append_array(out, "Int64", "offsets", 1, offs, VtuEncoding::Base64, 8);
  append_array(out, "UInt8", "types", 1, types, VtuEncoding::Base64, 16);
  out += "      </Cells>\n";
  if (!textures.empty() || !vectors.empty()) {
    out += "      <PointData>\n";
    for (const auto& t : textures) append_array(out, "Float64", t.name, 1, t.values, VtuEncoding::Base64, 6);
    for (const auto& [name, m] : vectors) append_array(out, "Float64", name, 3, rows3(m), VtuEncoding::Base64, 3);
    out += "      </PointData>\n";
  }
  out += "    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  write_file_atomically(path,
                        [&](std::ostream& os) { os.write(out.data(), static_cast<std::streamsize>(out.size())); });
}

}  // namespace cf
