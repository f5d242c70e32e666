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
  std::string name;                                       ///< MetaData "Name"
  std::vector<std::pair<std::string, std::string>> meta;  ///< every MetaData MD (Name, Value), trimmed
  std::string data_space, transformed_space;              ///< CoordinateSystemTransformMatrix
  std::vector<double> matrix;                             ///< its MatrixData (16 values) when present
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

std::vector<std::pair<std::string, std::string>> read_metadata(const XmlElement* md) {
  std::vector<std::pair<std::string, std::string>> out;
  if (!md) return out;
  for (const auto* m : md->children_named("MD")) {
    const XmlElement* n = m->child("Name");
    const XmlElement* v = m->child("Value");
    if (n) out.emplace_back(trim(n->text), v ? trim(v->text) : std::string());
  }
  return out;
}

const std::string* find_meta(const std::vector<std::pair<std::string, std::string>>& meta, std::string_view key) {
  for (const auto& [k, v] : meta)
    if (k == key) return &v;
  return nullptr;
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
  g.meta = read_metadata(da.child("MetaData"));
  if (const std::string* nm = find_meta(g.meta, "Name")) g.name = *nm;
  if (const XmlElement* cs = da.child("CoordinateSystemTransformMatrix")) {
    if (const XmlElement* d = cs->child("DataSpace")) g.data_space = trim(d->text);
    if (const XmlElement* t = cs->child("TransformedSpace")) g.transformed_space = trim(t->text);
    // The matrix is reported, never applied; one that is not 16 numbers is left out rather than
    // refused (the surface itself does not depend on it).
    if (const XmlElement* m = cs->child("MatrixData")) {
      io_detail::TokenReader tr(m->text, file, 0, m->text_line);
      std::string_view tok;
      double v = 0;
      bool ok = true;
      while (ok && tr.next(tok)) {
        ok = g.matrix.size() < 16 && io_detail::fast_double(tok, v);
        g.matrix.push_back(v);
      }
      if (!ok || g.matrix.size() != 16) g.matrix.clear();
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

std::vector<GiftiArray> read_arrays(const std::string& path,
                                    std::vector<std::pair<std::string, std::string>>* file_meta = nullptr) {
  const std::string text = io_detail::read_whole_file(path);
  const XmlElement root = io_detail::parse_xml(text, path);
  if (root.name != "GIFTI")
    throw_data_error("bad-format", path, root.line, "root element is <" + root.name + ">, expected <GIFTI>");
  if (file_meta) *file_meta = read_metadata(root.child("MetaData"));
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

SurfaceMesh read_gifti_surface(const std::string& path, SurfaceMetadata* meta) {
  std::vector<std::pair<std::string, std::string>> file_meta;
  const std::vector<GiftiArray> arrays = read_arrays(path, &file_meta);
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
  if (meta) {
    *meta = SurfaceMetadata{};
    meta->format = SurfaceFormat::Gifti;
    // The POINTSET array's metadata first (where the standard puts them), then the file's.
    auto get = [&](std::string_view key) {
      const std::string* v = find_meta(P->meta, key);
      if (!v) v = find_meta(file_meta, key);
      return v ? *v : std::string();
    };
    meta->structure_primary = get("AnatomicalStructurePrimary");
    meta->structure_secondary = get("AnatomicalStructureSecondary");
    meta->geometric_type = get("GeometricType");
    meta->data_space = P->data_space;
    meta->transformed_space = P->transformed_space;
    meta->has_transform = P->matrix.size() == 16;
    if (meta->has_transform)
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) meta->transform(r, c) = P->matrix[static_cast<std::size_t>(4 * r + c)];
  }
  return s;
}

std::vector<SurfaceTexture> read_gifti_textures(const std::string& path, std::vector<GiftiTextureInfo>* info,
                                                std::string* structure) {
  std::vector<SurfaceTexture> out;
  std::vector<std::pair<std::string, std::string>> file_meta;
  if (info) info->clear();
  for (const GiftiArray& a : read_arrays(path, &file_meta)) {
    if (a.dims.size() != 1) continue;
    if (info) info->push_back({a.intent});
    SurfaceTexture t;
    t.name = a.name;
    t.values.resize(a.count());
    for (std::size_t k = 0; k < t.values.size(); ++k) t.values[k] = a.at(k);
    out.push_back(std::move(t));
  }
  if (structure) {
    const std::string* v = find_meta(file_meta, "AnatomicalStructurePrimary");
    *structure = v ? *v : std::string();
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

using MetaList = std::vector<std::pair<std::string, std::string>>;

std::string metadata_xml(const MetaList& meta) {
  if (meta.empty()) return "<MetaData/>\n";
  std::string out = "<MetaData>\n";
  for (const auto& [k, v] : meta) out += "<MD><Name>" + cdata(k) + "</Name><Value>" + cdata(v) + "</Value></MD>\n";
  return out + "</MetaData>\n";
}

std::string gifti_header(std::size_t narrays, const MetaList& file_meta) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<!DOCTYPE GIFTI SYSTEM \"http://www.nitrc.org/frs/download.php/115/gifti.dtd\">\n"
         "<GIFTI Version=\"1.0\" NumberOfDataArrays=\"" +
         std::to_string(narrays) + "\">\n" + metadata_xml(file_meta) + "<LabelTable/>\n";
}

struct CoordSys {
  std::string data_space, transformed_space;
  Eigen::Matrix4d m;
};

void append_array(std::string& out, const char* intent, const char* dtype, std::size_t dim0, int dim1,
                  const std::string& payload_b64, const MetaList& meta, const CoordSys* coordsys) {
  out += "<DataArray Intent=\"";
  out += intent;
  out += "\" DataType=\"";
  out += dtype;
  out += "\" ArrayIndexingOrder=\"RowMajorOrder\" Dimensionality=\"" + std::to_string(dim1 > 0 ? 2 : 1) + "\" Dim0=\"" +
         std::to_string(dim0) + "\"";
  if (dim1 > 0) out += " Dim1=\"" + std::to_string(dim1) + "\"";
  out += " Encoding=\"Base64Binary\" Endian=\"LittleEndian\" ExternalFileName=\"\" ExternalFileOffset=\"\">\n";
  out += metadata_xml(meta);
  if (coordsys) {
    out += "<CoordinateSystemTransformMatrix><DataSpace>" + cdata(coordsys->data_space) +
           "</DataSpace><TransformedSpace>" + cdata(coordsys->transformed_space) + "</TransformedSpace><MatrixData>";
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) {
        if (r + c > 0) out += ' ';
        io_detail::append_g17(out, coordsys->m(r, c));
      }
    out += "</MatrixData></CoordinateSystemTransformMatrix>\n";
  }
  out += "<Data>" + payload_b64 + "</Data>\n</DataArray>\n";
}

// AnatomicalStructurePrimary values: the GIFTI 1.0 standard's (CortexLeft, CortexRight,
// CortexRightAndLeft, Cerebellum, Head, HippocampusLeft, HippocampusRight) and the further
// names of Workbench's StructureEnum. Checked with wb_command 1.5.0 -file-information:
// every name here but CortexRightAndLeft and Head (standard, shown as "Invalid" by Workbench,
// which calls both hemispheres "Cortex") is recognised.
constexpr const char* kStructures[] = {"CortexLeft",
                                       "CortexRight",
                                       "CortexRightAndLeft",
                                       "Cortex",
                                       "Cerebellum",
                                       "CerebellumLeft",
                                       "CerebellumRight",
                                       "Head",
                                       "HippocampusLeft",
                                       "HippocampusRight",
                                       "BrainStem",
                                       "AccumbensLeft",
                                       "AccumbensRight",
                                       "AmygdalaLeft",
                                       "AmygdalaRight",
                                       "CaudateLeft",
                                       "CaudateRight",
                                       "PallidumLeft",
                                       "PallidumRight",
                                       "PutamenLeft",
                                       "PutamenRight",
                                       "ThalamusLeft",
                                       "ThalamusRight",
                                       "DiencephalonVentralLeft",
                                       "DiencephalonVentralRight",
                                       "CerebellarWhiteMatterLeft",
                                       "CerebellarWhiteMatterRight",
                                       "CerebralWhiteMatterLeft",
                                       "CerebralWhiteMatterRight",
                                       "AllGreyMatter",
                                       "AllWhiteMatter",
                                       "OtherGreyMatter",
                                       "OtherWhiteMatter",
                                       "Other"};

constexpr const char* kSpaces[] = {"NIFTI_XFORM_UNKNOWN", "NIFTI_XFORM_SCANNER_ANAT", "NIFTI_XFORM_ALIGNED_ANAT",
                                   "NIFTI_XFORM_TALAIRACH", "NIFTI_XFORM_MNI_152"};

void check_space(const std::string& space, const std::string& path, const char* which) {
  for (const char* k : kSpaces)
    if (space == k) return;
  std::string all;
  for (const char* k : kSpaces) all += std::string(all.empty() ? "" : ", ") + k;
  throw UsageError(path + ": GIFTI " + which + " '" + space + "' is not a NIfTI space; use one of " + all);
}

void write_text(const std::string& path, const std::string& out) {
  write_file_atomically(path,
                        [&](std::ostream& os) { os.write(out.data(), static_cast<std::streamsize>(out.size())); });
}

}  // namespace

const char* gifti_geometric_type_name(GiftiGeometricType t) {
  switch (t) {
    case GiftiGeometricType::Anatomical:
      return "Anatomical";
    case GiftiGeometricType::Reconstruction:
      return "Reconstruction";
    case GiftiGeometricType::Inflated:
      return "Inflated";
    case GiftiGeometricType::VeryInflated:
      return "VeryInflated";
    case GiftiGeometricType::Spherical:
      return "Spherical";
    case GiftiGeometricType::SemiSpherical:
      return "SemiSpherical";
    case GiftiGeometricType::Ellipsoid:
      return "Ellipsoid";
    case GiftiGeometricType::Flat:
      return "Flat";
    case GiftiGeometricType::Hull:
      return "Hull";
  }
  return "Anatomical";
}

const char* gifti_intent_name(GiftiIntent i) {
  switch (i) {
    case GiftiIntent::Shape:
      return "NIFTI_INTENT_SHAPE";
    case GiftiIntent::None:
      return "NIFTI_INTENT_NONE";
    case GiftiIntent::Normal:
      return "NIFTI_INTENT_NORMAL";
  }
  return "NIFTI_INTENT_NONE";
}

std::string gifti_structure_name(const std::string& name) {
  const std::string low = io_detail::to_lower(name);
  if (low == "left" || low == "lh" || low == "l") return "CortexLeft";
  if (low == "right" || low == "rh" || low == "r") return "CortexRight";
  if (low == "both") return "Cortex";
  for (const char* k : kStructures)
    if (low == io_detail::to_lower(k)) return k;
  std::string all;
  for (const char* k : kStructures) all += std::string(all.empty() ? "" : ", ") + k;
  throw UsageError("unknown anatomical structure '" + name +
                   "'; use left/lh, right/rh, both, or a GIFTI AnatomicalStructurePrimary name: " + all);
}

void write_gifti_surface(const SurfaceMesh& s, const std::string& path, const GiftiSurfaceOptions& options) {
  check_space(options.data_space, path, "DataSpace");
  check_space(options.transformed_space, path, "TransformedSpace");
  if (!options.transform.allFinite())
    throw UsageError(path + ": the GIFTI coordinate transform has a non-finite entry");
  const auto nv = static_cast<std::size_t>(s.num_vertices());
  const auto nf = static_cast<std::size_t>(s.num_faces());
  std::string pos;
  if (options.precision == GiftiPrecision::Float32) {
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
  // The structure goes into the file's metadata (where Workbench looks first) and the
  // POINTSET's (where the standard puts it, with the secondary structure and geometric type).
  MetaList file_meta, point_meta;
  if (!options.structure.empty()) {
    const std::string st = gifti_structure_name(options.structure);
    file_meta.emplace_back("AnatomicalStructurePrimary", st);
    point_meta.emplace_back("AnatomicalStructurePrimary", st);
  }
  if (!options.structure_secondary.empty())
    point_meta.emplace_back("AnatomicalStructureSecondary", options.structure_secondary);
  point_meta.emplace_back("GeometricType", gifti_geometric_type_name(options.geometric_type));
  const CoordSys cs{options.data_space, options.transformed_space, options.transform};
  std::string out = gifti_header(2, file_meta);
  append_array(out, "NIFTI_INTENT_POINTSET",
               options.precision == GiftiPrecision::Float32 ? "NIFTI_TYPE_FLOAT32" : "NIFTI_TYPE_FLOAT64", nv, 3, pos,
               point_meta, &cs);
  append_array(out, "NIFTI_INTENT_TRIANGLE", "NIFTI_TYPE_INT32", nf, 3,
               io_detail::base64_encode(tri.data(), tri.size() * sizeof(std::int32_t)), {}, nullptr);
  out += "</GIFTI>\n";
  write_text(path, out);
}

void write_gifti_surface(const SurfaceMesh& s, const std::string& path, GiftiPrecision precision) {
  GiftiSurfaceOptions o;
  o.precision = precision;
  write_gifti_surface(s, path, o);
}

void write_gifti_textures(const std::vector<SurfaceTexture>& textures, const std::string& path,
                          const GiftiTextureOptions& options) {
  if (textures.empty()) throw UsageError(path + ": no textures to write");
  if (!options.intents.empty() && options.intents.size() != textures.size()) {
    throw UsageError(path + ": " + std::to_string(options.intents.size()) + " intents for " +
                     std::to_string(textures.size()) + " textures; give one intent per texture (or none)");
  }
  MetaList file_meta;
  if (!options.structure.empty())
    file_meta.emplace_back("AnatomicalStructurePrimary", gifti_structure_name(options.structure));
  std::string out = gifti_header(textures.size(), file_meta);
  for (std::size_t i = 0; i < textures.size(); ++i) {
    const SurfaceTexture& t = textures[i];
    if (t.values.size() != textures[0].values.size()) {
      throw UsageError(path + ": texture '" + t.name + "' has " + std::to_string(t.values.size()) + " values, '" +
                       textures[0].name + "' has " + std::to_string(textures[0].values.size()) +
                       "; all textures of one file must have one value per vertex");
    }
    // Float32, what Workbench and FreeSurfer write for shape data.
    std::vector<float> v(t.values.begin(), t.values.end());
    const GiftiIntent intent = options.intents.empty() ? GiftiIntent::Shape : options.intents[i];
    append_array(out, gifti_intent_name(intent), "NIFTI_TYPE_FLOAT32", v.size(), 0,
                 io_detail::base64_encode(v.data(), v.size() * sizeof(float)),
                 t.name.empty() ? MetaList{} : MetaList{{"Name", t.name}}, nullptr);
  }
  out += "</GIFTI>\n";
  write_text(path, out);
}

void write_gifti_textures(const std::vector<SurfaceTexture>& textures, const std::string& path) {
  write_gifti_textures(textures, path, GiftiTextureOptions{});
}

}  // namespace cf
