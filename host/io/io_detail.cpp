#include "host/io/io_detail.hpp"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <tuple>
#include <type_traits>

#include "host/core/input_file.hpp"
#include "host/core/memory_limit.hpp"

namespace cf::io_detail {

std::string read_whole_file(const std::string& path) { return read_input_file(path); }

std::string_view strip_bom(std::string_view data) {
  if (data.size() >= 3 && data.substr(0, 3) == "\xEF\xBB\xBF") data.remove_prefix(3);
  return data;
}

std::string_view line_text(std::string_view data, const std::string& file) {
  data = strip_bom(data);
  // Only a text file (no control byte but whitespace) is diagnosed; binary garbage with a CR
  // byte gets its format's own message.
  const bool text = std::none_of(data.begin(), data.end(), [](char ch) {
    const auto u = static_cast<unsigned char>(ch);
    return (u < 32 && u != '\t' && u != '\r' && u != '\v' && u != '\f') || u == 127;
  });
  if (text && data.find('\n') == std::string_view::npos && data.find('\r') != std::string_view::npos) {
    throw_data_error("bad-format", file, 1,
                     "the lines end with CR alone (classic Mac OS line ends; no LF in the file), so the whole file "
                     "reads as one line; convert the line ends to LF (e.g. tr '\\r' '\\n' < in > out)");
  }
  return data;
}

std::string to_lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

bool ends_with_ci(const std::string& path, std::string_view suffix) {
  if (path.size() < suffix.size()) return false;
  return to_lower(std::string_view(path).substr(path.size() - suffix.size())) == to_lower(suffix);
}

namespace {
inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }
}  // namespace

// ------------------------------------------------------------------ LineReader
LineReader::LineReader(std::string_view data, std::string file, char comment)
    : data_(data), file_(std::move(file)), comment_(comment) {}

bool LineReader::next_line() {
  while (pos_ < data_.size()) {
    std::size_t end = data_.find('\n', pos_);
    if (end == std::string_view::npos) end = data_.size();
    raw_ = data_.substr(pos_, end - pos_);
    pos_ = end < data_.size() ? end + 1 : end;
    ++line_;
    if (!raw_.empty() && raw_.back() == '\r') raw_.remove_suffix(1);
    tokens_.clear();
    std::size_t i = 0;
    while (i < raw_.size()) {
      while (i < raw_.size() && is_space(raw_[i])) ++i;
      if (i >= raw_.size()) break;
      if (comment_ != 0 && raw_[i] == comment_) break;
      std::size_t j = i;
      while (j < raw_.size() && !is_space(raw_[j])) ++j;
      tokens_.push_back(raw_.substr(i, j - i));
      i = j;
    }
    if (!tokens_.empty()) return true;
  }
  tokens_.clear();
  raw_ = {};
  return false;
}

// ------------------------------------------------------------------ TokenReader
TokenReader::TokenReader(std::string_view data, std::string file, char comment, long first_line)
    : data_(data), file_(std::move(file)), comment_(comment), line_(first_line) {}

bool TokenReader::next(std::string_view& tok) {
  while (pos_ < data_.size()) {
    char c = data_[pos_];
    if (c == '\n') {
      ++line_;
      ++pos_;
    } else if (is_space(c)) {
      ++pos_;
    } else if (comment_ != 0 && c == comment_) {
      while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
    } else {
      std::size_t j = pos_;
      while (j < data_.size() && !is_space(data_[j])) ++j;
      tok = data_.substr(pos_, j - pos_);
      tok_line_ = line_;
      pos_ = j;
      return true;
    }
  }
  tok_line_ = line_;
  return false;
}

// ------------------------------------------------------------------ numbers
std::string printable(std::string_view tok) {
  constexpr std::size_t kShow = 40;
  std::string s;
  for (char c : tok.substr(0, kShow)) {
    unsigned char u = static_cast<unsigned char>(c);
    if (u < 32 || u >= 127) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      s += buf;
    } else {
      s += c;
    }
  }
  if (tok.size() > kShow) s += "...";
  return "'" + s + "'";
}

namespace {
std::string quoted(std::string_view tok) { return printable(tok); }
}  // namespace

double parse_double(std::string_view tok, const std::string& file, long line, std::string_view what) {
  std::string_view t = tok;
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  double v = 0.0;
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v, std::chars_format::general);
  if (t.empty() || p != t.data() + t.size() || (ec != std::errc() && ec != std::errc::result_out_of_range)) {
    throw_data_error("bad-number", file, line,
                     "expected a number for " + std::string(what) + ", found " + quoted(tok) +
                         "; fix or remove the malformed value");
  }
  if (ec == std::errc::result_out_of_range) {
    // from_chars reports both overflow and underflow; strtod tells them apart (underflow to a
    // subnormal or zero is a legitimate tiny value, overflow becomes +-Inf and is refused by
    // parse_coordinate). The token has already been validated as a number, so strtod on a
    // NUL-terminated copy parses the same characters.
    std::string copy(t);
    v = std::strtod(copy.c_str(), nullptr);
  }
  return v;
}

double parse_coordinate(std::string_view tok, const std::string& file, long line, std::string_view what) {
  double v = parse_double(tok, file, line, what);
  if (!std::isfinite(v)) {
    throw_data_error("nan-coordinate", file, line,
                     std::string(what) + " is " + quoted(tok) +
                         " (not a finite number); every coordinate must be finite: fix the exporter "
                         "or remove the node");
  }
  return v;
}

long long parse_int(std::string_view tok, const std::string& file, long line, std::string_view what) {
  std::string_view t = tok;
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  long long v = 0;
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc() || p != t.data() + t.size()) {
    if (ec == std::errc::result_out_of_range) {
      throw_data_error("too-large", file, line, std::string(what) + " " + quoted(tok) + " does not fit in 64 bits");
    }
    throw_data_error("bad-number", file, line,
                     "expected an integer for " + std::string(what) + ", found " + quoted(tok) +
                         "; fix or remove the malformed value");
  }
  return v;
}

void check_count(long long n, const std::string& file, long line, std::string_view what, std::size_t remaining,
                 std::size_t min_bytes_each) {
  if (n < 0) {
    throw_data_error("bad-number", file, line,
                     std::string(what) + " is negative (" + std::to_string(n) + "); it must be >= 0");
  }
  if (n > kMaxMeshEntities) {
    throw_data_error("too-large", file, line,
                     std::string(what) + " " + std::to_string(n) + " exceeds the limit of " +
                         std::to_string(kMaxMeshEntities) +
                         " (refused before allocating); check the header or split the mesh");
  }
  if (min_bytes_each > 0 &&
      static_cast<unsigned long long>(n) > static_cast<unsigned long long>(remaining) / min_bytes_each) {
    throw_data_error("truncated", file, line,
                     std::string(what) + " " + std::to_string(n) + " cannot fit in the " + std::to_string(remaining) +
                         " bytes that follow (at least " + std::to_string(min_bytes_each) +
                         " bytes each); the file is truncated or the count is wrong");
  }
}

long long parse_count(std::string_view tok, const std::string& file, long line, std::string_view what,
                      std::size_t remaining, std::size_t min_bytes_each) {
  long long n = parse_int(tok, file, line, what);
  check_count(n, file, line, what, remaining, min_bytes_each);
  return n;
}

// ------------------------------------------------------------------ base64
namespace {
constexpr char kB64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
}

std::string base64_encode(const void* data, std::size_t n) {
  const auto* b = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= n; i += 3) {
    std::uint32_t v = (std::uint32_t(b[i]) << 16) | (std::uint32_t(b[i + 1]) << 8) | b[i + 2];
    out += kB64[(v >> 18) & 63];
    out += kB64[(v >> 12) & 63];
    out += kB64[(v >> 6) & 63];
    out += kB64[v & 63];
  }
  if (i < n) {
    std::uint32_t v = std::uint32_t(b[i]) << 16;
    if (i + 1 < n) v |= std::uint32_t(b[i + 1]) << 8;
    out += kB64[(v >> 18) & 63];
    out += kB64[(v >> 12) & 63];
    out += (i + 1 < n) ? kB64[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string base64_decode(std::string_view text, const std::string& file, long line) {
  static const auto table = [] {
    std::array<int, 256> t{};
    t.fill(-1);
    for (int k = 0; k < 64; ++k) t[static_cast<unsigned char>(kB64[k])] = k;
    return t;
  }();
  std::string out;
  out.reserve(text.size() / 4 * 3);
  std::uint32_t acc = 0;
  int nbits = 0;
  bool padding = false;
  long cur_line = line;
  for (char c : text) {
    if (c == '\n') ++cur_line;
    if (is_space(c)) continue;
    if (c == '=') {
      padding = true;
      continue;
    }
    int v = table[static_cast<unsigned char>(c)];
    if (v < 0 || padding) {
      throw_data_error("bad-format", file, cur_line,
                       std::string("invalid character ") + quoted(std::string_view(&c, 1)) +
                           " in base64 data; the array is corrupt (re-export the file)");
    }
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    nbits += 6;
    if (nbits >= 8) {
      nbits -= 8;
      out += static_cast<char>((acc >> nbits) & 0xFF);
    }
  }
  return out;
}

ReaderMemoryLimit reader_memory_limit() {
  ReaderMemoryLimit m;
  MemoryLimit lim;
  try {
    lim = resolve_memory_limit("");
  } catch (const UsageError&) {
    return m;  // malformed: the run's own check reports it with the variable's name
  }
  if (lim.enforce) {
    m.bytes = static_cast<double>(lim.bytes);
    m.source = lim.source;
  }
  return m;
}

std::string inflate_exact(std::string_view compressed, std::size_t expected, const std::string& file, long line) {
  std::string out(expected, '\0');
  z_stream zs{};
  // 15 + 32: accept both zlib and gzip headers (GIFTI writers differ).
  if (inflateInit2(&zs, 15 + 32) != Z_OK) throw_data_error("bad-format", file, line, "zlib init failed");
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data()));
  zs.avail_in = static_cast<uInt>(compressed.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(expected);
  int rc = inflate(&zs, Z_FINISH);
  std::size_t produced = expected - zs.avail_out;
  inflateEnd(&zs);
  if (rc != Z_STREAM_END || produced != expected) {
    throw_data_error(rc == Z_BUF_ERROR && produced == expected ? "count-mismatch" : "bad-format", file, line,
                     "compressed data array does not inflate to the " + std::to_string(expected) +
                         " bytes its Dim attributes imply (zlib status " + std::to_string(rc) + ", " +
                         std::to_string(produced) + " bytes); the array is corrupt or its Dim0/Dim1 are wrong");
  }
  return out;
}

// ------------------------------------------------------------------ XML
const std::string* XmlElement::attr(std::string_view key) const {
  for (const auto& [k, v] : attrs)
    if (k == key) return &v;
  return nullptr;
}

std::vector<const XmlElement*> XmlElement::children_named(std::string_view n) const {
  std::vector<const XmlElement*> r;
  for (const auto& c : children)
    if (c.name == n) r.push_back(&c);
  return r;
}

const XmlElement* XmlElement::child(std::string_view n) const {
  for (const auto& c : children)
    if (c.name == n) return &c;
  return nullptr;
}

namespace {
class XmlParser {
 public:
  XmlParser(std::string_view d, const std::string& f) : d_(d), file_(f) {}

  XmlElement parse_document() {
    skip_misc();
    if (pos_ >= d_.size()) throw_data_error("empty", file_, 1, "no XML root element (the file is empty)");
    if (d_[pos_] != '<') fail("the file does not start with XML markup; it is not a VTU/GIFTI XML file");
    XmlElement root = parse_element(0);
    skip_misc();
    if (pos_ < d_.size()) {
      throw_data_error("trailing-garbage", file_, line_,
                       "content after the closing tag of the root element <" + root.name + ">; remove it");
    }
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& msg) {
    if (pos_ >= d_.size()) throw_data_error("truncated", file_, line_, "file ends inside XML markup (" + msg + ")");
    throw_data_error("bad-format", file_, line_, msg);
  }

  void advance(std::size_t n) {
    for (std::size_t k = 0; k < n && pos_ < d_.size(); ++k, ++pos_)
      if (d_[pos_] == '\n') ++line_;
  }
  bool starts(std::string_view s) const { return d_.substr(pos_, s.size()) == s; }
  void skip_until(std::string_view end, const char* what) {
    std::size_t e = d_.find(end, pos_);
    if (e == std::string_view::npos) {
      throw_data_error("truncated", file_, line_, std::string("unterminated ") + what);
    }
    advance(e + end.size() - pos_);
  }
  void skip_ws() {
    while (pos_ < d_.size() && is_space(d_[pos_])) advance(1);
  }
  // Whitespace, <?..?>, <!-- -->, <!DOCTYPE ..> between elements.
  void skip_misc() {
    for (;;) {
      skip_ws();
      if (starts("<?")) {
        skip_until("?>", "<? declaration");
      } else if (starts("<!--")) {
        skip_until("-->", "comment");
      } else if (starts("<!DOCTYPE") || starts("<!doctype")) {
        // No internal subsets with '>' inside in GIFTI/VTU; a bracketed subset is skipped too.
        std::size_t b = d_.find('[', pos_), g = d_.find('>', pos_);
        if (b != std::string_view::npos && b < g) skip_until("]", "DOCTYPE");
        skip_until(">", "DOCTYPE");
      } else {
        return;
      }
    }
  }
  static bool name_char(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ':' || c == '-' || c == '.';
  }
  std::string parse_name() {
    std::size_t s = pos_;
    while (pos_ < d_.size() && name_char(d_[pos_])) ++pos_;
    if (pos_ == s) fail("expected an XML name after '<'");
    return std::string(d_.substr(s, pos_ - s));
  }
  std::string decode_entities(std::string_view v) {
    std::string r;
    r.reserve(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v[i] != '&') {
        r += v[i];
        continue;
      }
      std::size_t semi = v.find(';', i);
      if (semi == std::string_view::npos) fail("'&' without ';' in an attribute value");
      std::string_view ent = v.substr(i + 1, semi - i - 1);
      if (ent == "amp")
        r += '&';
      else if (ent == "lt")
        r += '<';
      else if (ent == "gt")
        r += '>';
      else if (ent == "quot")
        r += '"';
      else if (ent == "apos")
        r += '\'';
      else
        fail("unknown XML entity '&" + std::string(ent) + ";'");
      i = semi;
    }
    return r;
  }

  XmlElement parse_element(int depth) {
    if (depth > 64) fail("XML nesting deeper than 64 levels");
    XmlElement el;
    el.line = line_;
    advance(1);  // '<'
    el.name = parse_name();
    for (;;) {
      skip_ws();
      if (pos_ >= d_.size()) throw_data_error("truncated", file_, line_, "file ends inside the tag <" + el.name);
      if (starts("/>")) {
        advance(2);
        return el;
      }
      if (d_[pos_] == '>') {
        advance(1);
        break;
      }
      std::string key = parse_name();
      skip_ws();
      if (pos_ >= d_.size() || d_[pos_] != '=') fail("attribute '" + key + "' of <" + el.name + "> has no value");
      advance(1);
      skip_ws();
      if (pos_ >= d_.size() || (d_[pos_] != '"' && d_[pos_] != '\'')) {
        fail("attribute '" + key + "' of <" + el.name + "> is not quoted");
      }
      char q = d_[pos_];
      advance(1);
      std::size_t e = d_.find(q, pos_);
      if (e == std::string_view::npos) throw_data_error("truncated", file_, line_, "unterminated attribute value");
      std::string val = decode_entities(d_.substr(pos_, e - pos_));
      advance(e + 1 - pos_);
      el.attrs.emplace_back(std::move(key), std::move(val));
    }
    // Content. text_line is the line where the content starts, so a scanner that counts the
    // newlines of `text` from there gets exact lines (VTU/GIFTI data has no child markup).
    el.text_line = line_;
    for (;;) {
      if (pos_ >= d_.size()) {
        throw_data_error(
            "truncated", file_, line_,
            "file ends before </" + el.name + "> (element opened on line " + std::to_string(el.line) + ")");
      }
      if (starts("</")) {
        advance(2);
        std::string n = parse_name();
        if (n != el.name) {
          fail("closing tag </" + n + "> does not match <" + el.name + "> opened on line " + std::to_string(el.line));
        }
        skip_ws();
        if (pos_ >= d_.size() || d_[pos_] != '>') fail("malformed closing tag </" + n);
        advance(1);
        return el;
      }
      if (starts("<![CDATA[")) {
        advance(9);
        std::size_t e = d_.find("]]>", pos_);
        if (e == std::string_view::npos) throw_data_error("truncated", file_, line_, "unterminated CDATA section");
        el.text.append(d_.substr(pos_, e - pos_));
        advance(e + 3 - pos_);
      } else if (starts("<!--")) {
        skip_until("-->", "comment");
      } else if (starts("<?")) {
        skip_until("?>", "processing instruction");
      } else if (d_[pos_] == '<') {
        el.children.push_back(parse_element(depth + 1));
      } else {
        std::size_t e = d_.find('<', pos_);
        if (e == std::string_view::npos) e = d_.size();
        std::string_view chunk = d_.substr(pos_, e - pos_);
        if (chunk.find('&') != std::string_view::npos)
          el.text += decode_entities(chunk);
        else
          el.text.append(chunk);
        advance(e - pos_);
      }
    }
  }

  std::string_view d_;
  const std::string& file_;
  std::size_t pos_ = 0;
  long line_ = 1;
};
}  // namespace

XmlElement parse_xml(std::string_view data, const std::string& file) {
  return XmlParser(strip_bom(data), file).parse_document();
}

// ------------------------------------------------------------------ triangles
MatX3i drop_interface_triangles(const MatX4i& tets, const std::vector<std::array<index_t, 3>>& tris) {
  using Key = std::array<index_t, 3>;
  auto sorted = [](Key k) {
    std::sort(k.begin(), k.end());
    return k;
  };
  std::vector<Key> faces;
  faces.reserve(static_cast<std::size_t>(tets.rows()) * 4);
  for (Eigen::Index t = 0; t < tets.rows(); ++t) {
    const index_t a = tets(t, 0), b = tets(t, 1), c = tets(t, 2), d = tets(t, 3);
    faces.push_back(sorted({a, b, c}));
    faces.push_back(sorted({a, b, d}));
    faces.push_back(sorted({a, c, d}));
    faces.push_back(sorted({b, c, d}));
  }
  std::sort(faces.begin(), faces.end());
  std::vector<Key> kept;
  kept.reserve(tris.size());
  for (const Key& t : tris) {
    Key k = sorted(t);
    auto [lo, hi] = std::equal_range(faces.begin(), faces.end(), k);
    if (hi - lo == 2) continue;  // internal interface between two tets
    kept.push_back(t);
  }
  MatX3i out(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t i = 0; i < kept.size(); ++i)
    for (int j = 0; j < 3; ++j) out(static_cast<Eigen::Index>(i), j) = kept[i][static_cast<std::size_t>(j)];
  return out;
}

void append_g17(std::string& out, double x) {
  char buf[32];
  int n = std::snprintf(buf, sizeof buf, "%.17g", x);
  out.append(buf, static_cast<std::size_t>(n));
}

}  // namespace cf::io_detail

namespace cf::io_detail {

std::size_t scalar_size(Scalar s) {
  switch (s) {
    case Scalar::I8:
    case Scalar::U8:
      return 1;
    case Scalar::I16:
    case Scalar::U16:
      return 2;
    case Scalar::I32:
    case Scalar::U32:
    case Scalar::F32:
      return 4;
    case Scalar::I64:
    case Scalar::U64:
    case Scalar::F64:
      return 8;
  }
  return 0;
}

namespace {
template <class T>
T load_scalar(const char* bytes, std::size_t i, bool big_endian) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, bytes + i * sizeof(T), sizeof(T));
  // Host is little-endian (x86-64/aarch64 Linux); swap for big-endian data.
  if (big_endian) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

/// Calls f(T{}) with T the C++ type of `s`; a value-initialised result for an unknown tag.
template <class F>
auto visit_scalar_type(Scalar s, F&& f) {
  switch (s) {
    case Scalar::I8:
      return f(std::int8_t{});
    case Scalar::U8:
      return f(std::uint8_t{});
    case Scalar::I16:
      return f(std::int16_t{});
    case Scalar::U16:
      return f(std::uint16_t{});
    case Scalar::I32:
      return f(std::int32_t{});
    case Scalar::U32:
      return f(std::uint32_t{});
    case Scalar::I64:
      return f(std::int64_t{});
    case Scalar::U64:
      return f(std::uint64_t{});
    case Scalar::F32:
      return f(float{});
    case Scalar::F64:
      return f(double{});
  }
  return decltype(f(std::int8_t{})){};
}
}  // namespace

double scalar_as_double(const char* bytes, std::size_t i, Scalar s, bool be) {
  return visit_scalar_type(s, [&](auto tag) { return static_cast<double>(load_scalar<decltype(tag)>(bytes, i, be)); });
}

long long scalar_as_int(const char* bytes, std::size_t i, Scalar s, bool be) {
  return visit_scalar_type(s, [&](auto tag) -> long long {
    using T = decltype(tag);
    const T v = load_scalar<T>(bytes, i, be);
    if constexpr (std::is_floating_point_v<T>) {
      const double d = v;
      // Non-integral (or out of range) float used as an index: report as -1 (out of range).
      if (!(d >= -9.2e18 && d <= 9.2e18) || d != std::floor(d)) return -1;
      return static_cast<long long>(d);
    } else if constexpr (std::is_same_v<T, std::uint64_t>) {
      return v > static_cast<std::uint64_t>(std::numeric_limits<long long>::max()) ? -1 : static_cast<long long>(v);
    } else {
      return v;
    }
  });
}

std::string xml_escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '&':
        r += "&amp;";
        break;
      case '<':
        r += "&lt;";
        break;
      case '>':
        r += "&gt;";
        break;
      case '"':
        r += "&quot;";
        break;
      default:
        r += c;
    }
  }
  return r;
}

}  // namespace cf::io_detail
