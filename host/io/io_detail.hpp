#pragma once
// Internal helpers shared by the readers and writers of host/io (not part of the public API):
// whole-file loading, a line/token scanner that keeps line numbers, number parsing with
// std::from_chars on tokens of any length (never fixed-size buffers: the reference codes read
// 10-byte tokens and silently corrupt longer ones), base64, and a minimal XML scanner.
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "host/core/error.hpp"
#include "host/io/mesh_io.hpp"
#include "host/mesh/mesh_source_info.hpp"
#include "host/mesh/surface_mesh.hpp"
#include "host/mesh/tet_mesh.hpp"

namespace cf::io_detail {

/// The whole file as bytes (read_input_file: regular files only). Throws IoError naming the
/// path when it is not a regular file or cannot be opened/read.
std::string read_whole_file(const std::string& path);

/// Checks every surface reader's result before it is returned: at least one vertex and one
/// triangle (kind "empty": 0 facets / 0 vertices would crash every later step) and coordinates
/// inside the accepted range (kind "coordinate-range", host/mesh/coordinate_range.hpp; vertices
/// named 0-based). `faces_word` says what the format calls its triangles ("facets").
void check_surface_read(const SurfaceMesh& s, const std::string& path, std::string_view faces_word = "triangles");

/// `data` without a leading UTF-8 byte-order mark (EF BB BF), which some editors write at the
/// start of text files; every text format reader (and XML) accepts one.
std::string_view strip_bom(std::string_view data);

/// Text of a line-based format: strip_bom, then refuses (kind "bad-format", file:1) a text file
/// (no control bytes but whitespace) whose lines end with CR alone (classic Mac OS): with no LF anywhere the whole file
/// would be one line, and the count errors that follow would not say why.
std::string_view line_text(std::string_view data, const std::string& file);

/// A token or line for a message: at most 40 characters, bytes outside printable ASCII as
/// \xNN (a binary file's bytes are never printed raw), in single quotes.
std::string printable(std::string_view tok);

/// Lowercase copy of an extension-like string.
std::string to_lower(std::string_view s);

/// True when `path` ends with `suffix` (case-insensitive).
bool ends_with_ci(const std::string& path, std::string_view suffix);

/// Line-oriented scanner over a text buffer. Accepts LF and CRLF line ends. Lines that are
/// blank (or, when `comment` != 0, start with `comment` after leading blanks) are skipped by
/// next_line(). Tokens are whitespace-separated views into the buffer.
class LineReader {
 public:
  LineReader(std::string_view data, std::string file, char comment = 0);
  /// Advances to the next non-blank line; false at end of data.
  bool next_line();
  const std::vector<std::string_view>& tokens() const { return tokens_; }
  std::string_view raw_line() const { return raw_; }
  long line() const { return line_; }
  /// Bytes not yet consumed (used to refuse counts that cannot fit in the rest of the file
  /// before allocating).
  std::size_t remaining_bytes() const { return data_.size() - pos_; }
  const std::string& file() const { return file_; }

 private:
  std::string_view data_;
  std::string file_;
  char comment_;
  std::size_t pos_ = 0;
  long line_ = 0;  ///< 1-based number of the current line (0 before the first)
  std::string_view raw_;
  std::vector<std::string_view> tokens_;
};

/// Free-format token scanner (Medit, OFF headers, XML ASCII payloads): whitespace-separated
/// tokens with the 1-based line of each; `comment` starts a comment to end of line.
class TokenReader {
 public:
  TokenReader(std::string_view data, std::string file, char comment = 0, long first_line = 1);
  /// Next token; false at end. line() is the line of the returned token.
  bool next(std::string_view& tok);
  long line() const { return tok_line_; }
  /// Line of the current read position (after the last token).
  long position_line() const { return line_; }
  std::size_t remaining_bytes() const { return data_.size() - pos_; }
  const std::string& file() const { return file_; }

 private:
  std::string_view data_;
  std::string file_;
  char comment_;
  std::size_t pos_ = 0;
  long line_;
  long tok_line_ = 0;
};

/// Parses a whole token as a double (a leading '+' is allowed; "nan"/"inf" parse and are
/// returned as such). Throws DataError "bad-number" naming file:line and `what` when the
/// token is not entirely a number (e.g. "1.2.3").
double parse_double(std::string_view tok, const std::string& file, long line, std::string_view what);

/// parse_double that also refuses NaN/Inf (kind "nan-coordinate").
double parse_coordinate(std::string_view tok, const std::string& file, long line, std::string_view what);

/// Fast paths for the hot loops: true when `tok` is entirely a finite double / an int64
/// (no leading '+', no range error). Callers fall back to parse_coordinate / parse_int, which
/// build the error message, only when these return false.
inline bool fast_double(std::string_view tok, double& v) {
  auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v, std::chars_format::general);
  return ec == std::errc() && p == tok.data() + tok.size() && !tok.empty() && std::isfinite(v);
}
inline bool fast_int(std::string_view tok, long long& v) {
  auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  return ec == std::errc() && p == tok.data() + tok.size() && !tok.empty();
}

/// Parses a whole token as an integer; "bad-number" otherwise.
long long parse_int(std::string_view tok, const std::string& file, long line, std::string_view what);

/// Parses a declared entity count: an integer >= 0 and <= kMaxMeshEntities ("too-large"
/// otherwise), and small enough that `count * min_bytes_each <= remaining` ("truncated":
/// the file cannot possibly hold that many). Checked before anything is allocated.
long long parse_count(std::string_view tok, const std::string& file, long line, std::string_view what,
                      std::size_t remaining, std::size_t min_bytes_each);

/// Same checks for a count that was read from binary data.
void check_count(long long n, const std::string& file, long line, std::string_view what, std::size_t remaining,
                 std::size_t min_bytes_each);

/// Base64 (RFC 4648, standard alphabet, '=' padding). Hand-written: no base64 library is in
/// the dependency list and the algorithm is a few lines. Decoding skips whitespace and throws
/// DataError "bad-format" (file:line) on any other character outside the alphabet.
std::string base64_encode(const void* data, std::size_t n);
std::string base64_decode(std::string_view text, const std::string& file, long line);

/// Bytes a reader may allocate for decoded (e.g. decompressed) data, with where the number comes
/// from: resolve_memory_limit("") of host/core/memory_limit.hpp ($CORTEXFOLD_MEMORY_LIMIT, else
/// the available memory); 0 when unknown, "off" or malformed (no bound: the run's own check
/// reports a malformed value).
struct ReaderMemoryLimit {
  double bytes = 0;
  std::string source;
};
ReaderMemoryLimit reader_memory_limit();

/// zlib/gzip inflate (GIFTI GZipBase64Binary). `expected` is the exact decompressed size.
std::string inflate_exact(std::string_view compressed, std::size_t expected, const std::string& file, long line);

/// A minimal XML scanner for VTU and GIFTI. Hand-written because no XML library is in the
/// dependency list; it handles exactly what those formats use: <?..?> declarations,
/// <!DOCTYPE ..>, <!-- comments -->, start/end/empty tags with quoted attributes (the five
/// predefined entities decoded), text and <![CDATA[..]]> content. No namespaces, no DTD
/// processing, no external entities.
struct XmlElement {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attrs;
  long line = 0;       ///< line of the start tag
  std::string text;    ///< concatenated direct text/CDATA content (raw, untrimmed)
  long text_line = 0;  ///< line where the content starts (right after the start tag)
  std::vector<XmlElement> children;
  /// Attribute value or nullptr.
  const std::string* attr(std::string_view key) const;
  /// Direct children named `n`.
  std::vector<const XmlElement*> children_named(std::string_view n) const;
  const XmlElement* child(std::string_view n) const;
};

/// Parses a whole document into its root element. Throws DataError "bad-format" (file:line)
/// on malformed markup, "empty" on an empty file, "truncated" on unclosed elements.
XmlElement parse_xml(std::string_view data, const std::string& file);

/// s with the XML special characters & < > " replaced by their entities (attribute values, text).
std::string xml_escape(const std::string& s);

/// Reorders/filters the triangles a volume-mesh file lists (Medit, Gmsh, VTU) before they are
/// kept in TetMesh::file_triangles: those formats may also list internal interfaces between
/// sub-domains (faces shared by two tets); those are dropped so the remaining list can be
/// compared with the derived boundary. O((T + B) log(T + B)).
MatX3i drop_interface_triangles(const MatX4i& tets, const std::vector<std::array<index_t, 3>>& tris);

/// read_tet_mesh that also returns the provenance (mesh_io.cpp).
TetMesh read_tet_mesh_with_info(const std::string& path, MeshFormat fmt, MeshSourceInfo& info);

/// Per-format parsers (data = the whole file; `file` = path for messages).
TetMesh parse_netgen(std::string_view data, const std::string& file, MeshSourceInfo& info);
TetMesh parse_medit(std::string_view data, const std::string& file, MeshSourceInfo& info);
TetMesh parse_gmsh(std::string_view data, const std::string& file, MeshSourceInfo& info);
TetMesh parse_vtu(std::string_view data, const std::string& file, MeshSourceInfo& info);

/// Scalar element types of binary arrays (VTU DataArray type=, GIFTI DataType=, PLY).
enum class Scalar { I8, U8, I16, U16, I32, U32, I64, U64, F32, F64 };
std::size_t scalar_size(Scalar s);
/// Element i of a packed array of `s` values, converted to double / int64 (byte-swapped when
/// `big_endian`). `bytes` must hold at least (i+1)*scalar_size(s) bytes.
double scalar_as_double(const char* bytes, std::size_t i, Scalar s, bool big_endian);
long long scalar_as_int(const char* bytes, std::size_t i, Scalar s, bool big_endian);
inline bool scalar_is_float(Scalar s) { return s == Scalar::F32 || s == Scalar::F64; }

/// Appends "%.17g" of x (shortest round-trip formatting would also do; %.17g is what the
/// Netgen writer promises).
void append_g17(std::string& out, double x);

}  // namespace cf::io_detail
