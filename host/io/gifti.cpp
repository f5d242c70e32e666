// GIFTI (.gii) surfaces and shape/func textures, after the GIFTI 1.0 spec
// (https://www.nitrc.org/projects/gifti/). Read: Encoding ASCII, Base64Binary and
// GZipBase64Binary (zlib or gzip stream), either Endian, RowMajorOrder and ColumnMajorOrder
// (rh.gii in the shared data is ColumnMajorOrder: its triangles are only manifold when read
// column-major, as nibabel does), DataType UINT8/INT8/INT16/UINT16/INT32/UINT32/INT64/UINT64/
// FLOAT32/FLOAT64. ExternalFileBinary is "unsupported". CoordinateSystemTransformMatrix is
// not applied (as nibabel's agg_data does not). Written: Base64Binary, LittleEndian,
// RowMajorOrder; base64 is hand-written (io_detail) because no base64 library is among the
// dependencies.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "host/core/atomic_file.hpp"
#include "host/io/io_detail.hpp"
#include "host/io/surface_formats.hpp"

namespace cf {

using io_detail::Scalar;
using io_detail::XmlElement;

namespace {

struct GiftiArray {
  std::string intent;
  std::string name;  ///< MetaData "Name"
  Scalar type{};
  std::vector<long long> dims;
  bool column_major = false;
  std::string bytes;          ///< binary payload (little/big endian per `big_endian`)
  std::vector<double> ascii;  ///< ASCII payload
  bool is_ascii = false;
  bool big_endian = false;
  long line = 0;
  std::size_t count() const {
    std::size_t n = 1;
    for (long long d : dims) n *= static_cast<std::size_t>(d);
    return n;
  }
  double at(std::size_t k) const {
    return is_ascii ? ascii[k] : io_detail::scalar_as_double(bytes.data(), k, type, big_endian);
  }
  long long at_int(std::size_t k) const {
    if (is_ascii) {
      const double d = ascii[k];
      return d == static_cast<double>(static_cast<long long>(d)) ? static_cast<long long>(d) : -1;
    }
    return io_detail::scalar_as_int(bytes.data(), k, type, big_endian);
  }
  /// Element (r, c) of a 2-D array with dims[0] rows, honouring ArrayIndexingOrder.
  std::size_t idx(std::size_t r, std::size_t c) const {
    return column_major ? c * static_cast<std::size_t>(dims[0]) + r : r * static_cast<std::size_t>(dims[1]) + c;
  }
};

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

// Running total of what the arrays decoded so far hold (the payload plus its values as doubles),
// checked against reader_memory_limit before each array is decoded, so that a small compressed
// file whose Dim attributes honestly declare gigabytes (a decompression bomb) is refused before
// it is inflated.
struct DecodeBudget {
  io_detail::ReaderMemoryLimit limit = io_detail::reader_memory_limit();
  double used = 0;
};

GiftiArray decode_array(const XmlElement& da, const std::string& file, DecodeBudget& budget) {
  GiftiArray g;
  g.line = da.line;
  auto need = [&](const char* key) -> const std::string& {
    const std::string* v = da.attr(key);
    if (!v) throw_data_error("bad-format", file, da.line, std::string("DataArray lacks the ") + key + " attribute");
    return *v;
  };
  g.intent = need("Intent");
  const std::string& dt = need("DataType");
  static const std::pair<const char*, Scalar> kTypes[] = {
      {"NIFTI_TYPE_UINT8", Scalar::U8},   {"NIFTI_TYPE_INT8", Scalar::I8},    {"NIFTI_TYPE_INT16", Scalar::I16},
      {"NIFTI_TYPE_UINT16", Scalar::U16}, {"NIFTI_TYPE_INT32", Scalar::I32},  {"NIFTI_TYPE_UINT32", Scalar::U32},
      {"NIFTI_TYPE_INT64", Scalar::I64},  {"NIFTI_TYPE_UINT64", Scalar::U64}, {"NIFTI_TYPE_FLOAT32", Scalar::F32},
      {"NIFTI_TYPE_FLOAT64", Scalar::F64}};
  bool found = false;
  for (const auto& [n, s] : kTypes)
    if (dt == n) {
      g.type = s;
      found = true;
    }
  if (!found) throw_data_error("unsupported", file, da.line, "DataType '" + dt + "' is not supported");
  const long long ndim = io_detail::parse_int(need("Dimensionality"), file, da.line, "Dimensionality");
  if (ndim < 1 || ndim > 6) throw_data_error("bad-format", file, da.line, "Dimensionality must be 1..6");
  unsigned long long total = 1;
  for (long long k = 0; k < ndim; ++k) {
    const std::string key = "Dim" + std::to_string(k);
    const long long d = io_detail::parse_count(need(key.c_str()), file, da.line, key, SIZE_MAX, 0);
    total *= static_cast<unsigned long long>(d);
    if (total > static_cast<unsigned long long>(kMaxMeshEntities) * 3) {
      throw_data_error("too-large", file, da.line,
                       "the array's dimensions multiply to more than " + std::to_string(kMaxMeshEntities * 3) +
                           " values (refused before allocating); check Dim0..Dim" + std::to_string(ndim - 1));
    }
    g.dims.push_back(d);
  }
  if (const std::string* o = da.attr("ArrayIndexingOrder")) g.column_major = *o == "ColumnMajorOrder";
  if (const std::string* e = da.attr("Endian")) g.big_endian = *e == "BigEndian";
  if (const XmlElement* md = da.child("MetaData")) {
    for (const auto* m : md->children_named("MD")) {
      const XmlElement* n = m->child("Name");
      const XmlElement* v = m->child("Value");
      if (n && v && trim(n->text) == "Name") g.name = trim(v->text);
    }
  }
  const std::string& enc = need("Encoding");
  const XmlElement* data = da.child("Data");
  if (!data) throw_data_error("bad-format", file, da.line, "DataArray has no <Data> element");
  const std::size_t n = g.count();
  if (enc == "ASCII") {
    g.is_ascii = true;
    io_detail::TokenReader tr(data->text, file, 0, data->text_line);
    std::string_view tok;
    g.ascii.reserve(std::min(n, data->text.size() / 2 + 1));  // bounded by the text, not the header
    while (tr.next(tok)) {
      if (g.ascii.size() == n) {
        throw_data_error("count-mismatch", file, tr.line(),
                         "more than the " + std::to_string(n) + " values the Dim attributes declare");
      }
      g.ascii.push_back(io_detail::parse_double(tok, file, tr.line(), "GIFTI ASCII value"));
    }
    if (g.ascii.size() != n) {
      throw_data_error("count-mismatch", file, data->line,
                       std::to_string(g.ascii.size()) + " values, but the Dim attributes declare " + std::to_string(n));
    }
    return g;
  }
  if (enc == "ExternalFileBinary") {
    throw_data_error("unsupported", file, da.line,
                     "ExternalFileBinary encoding is not supported; re-save with Base64Binary (e.g. nibabel "
                     "or wb_command -gifti-convert BASE64_BINARY)");
  }
  const std::size_t want = n * io_detail::scalar_size(g.type);
  budget.used += static_cast<double>(want) + 8.0 * static_cast<double>(n);
  if (budget.limit.bytes > 0 && budget.used > budget.limit.bytes) {
    throw_data_error(
        "memory", file, da.line,
        fmt::format("DataArray '{}' ({} values of {}) would bring the decoded arrays to {:.4g} MiB, more "
                    "than {} allows ({:.4g} MiB); the Dim attributes are wrong or the file is a "
                    "decompression bomb (set CORTEXFOLD_MEMORY_LIMIT to raise the bound)",
                    g.intent, n, dt, budget.used / 1048576.0, budget.limit.source, budget.limit.bytes / 1048576.0));
  }
  if (enc == "Base64Binary") {
    g.bytes = io_detail::base64_decode(data->text, file, data->text_line);
  } else if (enc == "GZipBase64Binary") {
    const std::string z = io_detail::base64_decode(data->text, file, data->text_line);
    // deflate cannot expand data more than ~1032:1; a larger claim is a corrupt header and is
    // refused before allocating the output.
    if (want > 1032 * z.size() + 1024) {
      throw_data_error("count-mismatch", file, data->line,
                       "Dim/DataType declare " + std::to_string(want) + " bytes, more than " +
                           std::to_string(z.size()) + " compressed bytes can hold; the Dim attributes are wrong");
    }
    g.bytes = io_detail::inflate_exact(z, want, file, data->text_line);
  } else {
    throw_data_error("bad-format", file, da.line, "unknown Encoding '" + enc + "'");
  }
  if (g.bytes.size() != want) {
    throw_data_error("count-mismatch", file, data->line,
                     "decoded " + std::to_string(g.bytes.size()) + " bytes, but Dim/DataType declare " +
                         std::to_string(want) + " (" + std::to_string(n) + " values of " + dt + ")");
  }
  return g;
}

std::vector<GiftiArray> read_arrays(const std::string& path) {
  const std::string text = io_detail::read_whole_file(path);
  const XmlElement root = io_detail::parse_xml(text, path);
  if (root.name != "GIFTI")
    throw_data_error("bad-format", path, root.line, "root element is <" + root.name + ">, expected <GIFTI>");
  std::vector<GiftiArray> arrays;
  DecodeBudget budget;
  for (const XmlElement* da : root.children_named("DataArray")) arrays.push_back(decode_array(*da, path, budget));
  if (const std::string* nda = root.attr("NumberOfDataArrays")) {
    const long long declared = io_detail::parse_int(*nda, path, root.line, "NumberOfDataArrays");
    if (declared != static_cast<long long>(arrays.size())) {
      throw_data_error("count-mismatch", path, root.line,
                       "NumberOfDataArrays=" + std::to_string(declared) + " but the file holds " +
                           std::to_string(arrays.size()) + " DataArray elements");
    }
  }
  return arrays;
}

}  // namespace

SurfaceMesh read_gifti_surface(const std::string& path) {
  const std::vector<GiftiArray> arrays = read_arrays(path);
  const GiftiArray *P = nullptr, *T = nullptr;
  for (const auto& a : arrays) {
    if (a.intent != "NIFTI_INTENT_POINTSET" && a.intent != "NIFTI_INTENT_TRIANGLE") continue;
    const GiftiArray*& slot = a.intent == "NIFTI_INTENT_POINTSET" ? P : T;
    if (slot)
      throw_data_error("bad-format", path, a.line, "a second " + a.intent + " array; a surface file holds one of each");
    slot = &a;
  }
  if (!P || !T) {
    throw_data_error("bad-format", path, 0,
                     std::string("no ") + (!P ? "NIFTI_INTENT_POINTSET" : "NIFTI_INTENT_TRIANGLE") +
                         " array; is this a .surf.gii surface (not a shape/func/label file)?");
  }
  if (P->dims.size() != 2 || P->dims[1] != 3) throw_data_error("bad-format", path, P->line, "POINTSET must be #V x 3");
  if (T->dims.size() != 2 || T->dims[1] != 3) throw_data_error("bad-format", path, T->line, "TRIANGLE must be #F x 3");
  if (io_detail::scalar_is_float(T->type) && !T->is_ascii) {
    throw_data_error("bad-format", path, T->line,
                     "TRIANGLE array has a floating-point DataType; expected NIFTI_TYPE_INT32");
  }
  SurfaceMesh s;
  s.source = path;
  const auto nv = static_cast<std::size_t>(P->dims[0]);
  const auto nf = static_cast<std::size_t>(T->dims[0]);
  s.V.resize(static_cast<Eigen::Index>(nv), 3);
  for (std::size_t i = 0; i < nv; ++i)
    for (std::size_t k = 0; k < 3; ++k) {
      const double v = P->at(P->idx(i, k));
      if (!std::isfinite(v)) {
        throw_data_error(
            "nan-coordinate", path, P->line,
            "vertex " + std::to_string(i) + " (0-based) has a non-finite coordinate; every coordinate must be finite");
      }
      s.V(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = v;
    }
  s.F.resize(static_cast<Eigen::Index>(nf), 3);
  for (std::size_t f = 0; f < nf; ++f)
    for (std::size_t k = 0; k < 3; ++k) {
      const long long v = T->at_int(T->idx(f, k));
      if (v < 0 || v >= static_cast<long long>(nv)) {
        throw_data_error("index-range", path, T->line,
                         "triangle " + std::to_string(f) + " refers to vertex " + std::to_string(v) +
                             " but vertex indices run from 0 to " + std::to_string(static_cast<long long>(nv) - 1) +
                             " (0-based)");
      }
      s.F(static_cast<Eigen::Index>(f), static_cast<Eigen::Index>(k)) = static_cast<index_t>(v);
    }
  io_detail::check_surface_read(s, path);
  return s;
}

std::vector<SurfaceTexture> read_gifti_textures(const std::string& path) {
  std::vector<SurfaceTexture> out;
  for (const GiftiArray& a : read_arrays(path)) {
    if (a.dims.size() != 1) continue;
    SurfaceTexture t;
    t.name = a.name;
    t.values.resize(a.count());
    for (std::size_t k = 0; k < t.values.size(); ++k) t.values[k] = a.at(k);
    out.push_back(std::move(t));
  }
  return out;
}

namespace {

std::string cdata(const std::string& s) {
  // "]]>" cannot appear inside CDATA: split it across two sections.
  std::string r = "<![CDATA[";
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.compare(i, 3, "]]>") == 0) {
      r += "]]]]><![CDATA[>";
      i += 2;
    } else {
      r += s[i];
    }
  }
  return r + "]]>";
}

std::string gifti_header(std::size_t narrays) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<!DOCTYPE GIFTI SYSTEM \"http://www.nitrc.org/frs/download.php/115/gifti.dtd\">\n"
         "<GIFTI Version=\"1.0\" NumberOfDataArrays=\"" +
         std::to_string(narrays) + "\">\n<MetaData/>\n<LabelTable/>\n";
}

void append_array(std::string& out, const char* intent, const char* dtype, std::size_t dim0, int dim1,
                  const std::string& payload_b64, const std::string& name, bool coordsys) {
  out += "<DataArray Intent=\"";
  out += intent;
  out += "\" DataType=\"";
  out += dtype;
  out += "\" ArrayIndexingOrder=\"RowMajorOrder\" Dimensionality=\"" + std::to_string(dim1 > 0 ? 2 : 1) + "\" Dim0=\"" +
         std::to_string(dim0) + "\"";
  if (dim1 > 0) out += " Dim1=\"" + std::to_string(dim1) + "\"";
  out += " Encoding=\"Base64Binary\" Endian=\"LittleEndian\" ExternalFileName=\"\" ExternalFileOffset=\"\">\n";
  if (name.empty())
    out += "<MetaData/>\n";
  else
    out += "<MetaData><MD><Name>" + cdata("Name") + "</Name><Value>" + cdata(name) + "</Value></MD></MetaData>\n";
  if (coordsys) {
    out += "<CoordinateSystemTransformMatrix><DataSpace>" + cdata("NIFTI_XFORM_UNKNOWN") +
           "</DataSpace><TransformedSpace>" + cdata("NIFTI_XFORM_UNKNOWN") +
           "</TransformedSpace><MatrixData>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</MatrixData>"
           "</CoordinateSystemTransformMatrix>\n";
  }
  out += "<Data>" + payload_b64 + "</Data>\n</DataArray>\n";
}

}  // namespace

void write_gifti_surface(const SurfaceMesh& s, const std::string& path, GiftiPrecision precision) {
  const auto nv = static_cast<std::size_t>(s.num_vertices());
  const auto nf = static_cast<std::size_t>(s.num_faces());
  std::string pos;
  if (precision == GiftiPrecision::Float32) {
    std::vector<float> v(nv * 3);
    for (std::size_t i = 0; i < nv; ++i)
      for (int k = 0; k < 3; ++k)
        v[3 * i + static_cast<std::size_t>(k)] = static_cast<float>(s.V(static_cast<Eigen::Index>(i), k));
    pos = io_detail::base64_encode(v.data(), v.size() * sizeof(float));
  } else {
    std::vector<double> v(nv * 3);
    for (std::size_t i = 0; i < nv; ++i)
      for (int k = 0; k < 3; ++k) v[3 * i + static_cast<std::size_t>(k)] = s.V(static_cast<Eigen::Index>(i), k);
    pos = io_detail::base64_encode(v.data(), v.size() * sizeof(double));
  }
  std::vector<std::int32_t> tri(nf * 3);
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) tri[3 * f + static_cast<std::size_t>(k)] = s.F(static_cast<Eigen::Index>(f), k);
  std::string out = gifti_header(2);
  append_array(out, "NIFTI_INTENT_POINTSET",
               precision == GiftiPrecision::Float32 ? "NIFTI_TYPE_FLOAT32" : "NIFTI_TYPE_FLOAT64", nv, 3, pos, "",
               true);
  append_array(out, "NIFTI_INTENT_TRIANGLE", "NIFTI_TYPE_INT32", nf, 3,
               io_detail::base64_encode(tri.data(), tri.size() * sizeof(std::int32_t)), "", false);
  out += "</GIFTI>\n";
  write_file_atomically(path,
                        [&](std::ostream& os) { os.write(out.data(), static_cast<std::streamsize>(out.size())); });
}

void write_gifti_textures(const std::vector<SurfaceTexture>& textures, const std::string& path) {
  if (textures.empty()) throw UsageError(path + ": no textures to write");
  std::string out = gifti_header(textures.size());
  for (const auto& t : textures) {
    if (t.values.size() != textures[0].values.size()) {
      throw UsageError(path + ": texture '" + t.name + "' has " + std::to_string(t.values.size()) + " values, '" +
                       textures[0].name + "' has " + std::to_string(textures[0].values.size()) +
                       "; all textures of one file must have one value per vertex");
    }
    // Float32, what Workbench and FreeSurfer write for shape data.
    std::vector<float> v(t.values.begin(), t.values.end());
    append_array(out, "NIFTI_INTENT_SHAPE", "NIFTI_TYPE_FLOAT32", v.size(), 0,
                 io_detail::base64_encode(v.data(), v.size() * sizeof(float)), t.name, false);
  }
  out += "</GIFTI>\n";
  write_file_atomically(path,
                        [&](std::ostream& os) { os.write(out.data(), static_cast<std::streamsize>(out.size())); });
}

}  // namespace cf
