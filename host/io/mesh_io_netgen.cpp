// Netgen "neutral" / Tallinen .mesh reader (model.md §1):
//   nn
//   x y z                  (nn lines)
//   ne
//   d i1 i2 i3 i4          (ne lines; d = sub-domain id, node ids 1-based)
//   nf
//   b j1 j2 j3             (nf lines; boundary triangles, 1-based)
// One record per line (LF or CRLF); blank lines anywhere are ignored; anything after the last
// triangle is "trailing-garbage".
#include <string>

#include "host/io/io_detail.hpp"

namespace cf::io_detail {

namespace {

// Minimum bytes of one record ("0 0 0\n" etc.): bounds a declared count by the file size.
constexpr std::size_t kMinNodeBytes = 6, kMinTetBytes = 10, kMinTriBytes = 8;

long long read_count_line(LineReader& lr, const char* what, const char* section, std::size_t min_bytes) {
  if (!lr.next_line()) {
    throw_data_error(
        "truncated", lr.file(), lr.line(),
        std::string("file ends where the ") + what + " was expected; the " + section + " section is missing");
  }
  if (lr.tokens().size() != 1) {
    throw_data_error("bad-format", lr.file(), lr.line(),
                     std::string("expected a single integer (the ") + what + "), found " +
                         std::to_string(lr.tokens().size()) +
                         " values; the preceding section has more records than its count says, or the "
                         "count line is malformed");
  }
  return parse_count(lr.tokens()[0], lr.file(), lr.line(), what, lr.remaining_bytes(), min_bytes);
}

void require_record(LineReader& lr, long long i, long long n, std::size_t ntok, const char* what, const char* layout) {
  if (!lr.next_line()) {
    throw_data_error("truncated", lr.file(), lr.line(),
                     "file ends after " + std::to_string(i) + " of " + std::to_string(n) + " " + what +
                         "; the file is truncated or the count is too large");
  }
  if (lr.tokens().size() != ntok) {
    const bool looks_like_count = lr.tokens().size() == 1;
    throw_data_error(
        looks_like_count ? "count-mismatch" : "bad-format", lr.file(), lr.line(),
        "expected " + std::to_string(ntok) + " values (" + layout + ") for record " + std::to_string(i + 1) + " of " +
            std::to_string(n) + " " + what + ", found " + std::to_string(lr.tokens().size()) +
            (looks_like_count ? "; the declared count is larger than the number of records" : "; fix the record"));
  }
}

index_t node_index(std::string_view tok, LineReader& lr, long long nn, const char* what) {
  long long v = parse_int(tok, lr.file(), lr.line(), what);
  if (v < 1 || v > nn) {
    throw_data_error("index-range", lr.file(), lr.line(),
                     std::string(what) + " refers to node " + std::to_string(v) + " but node ids run from 1 to " +
                         std::to_string(nn) + " (1-based); fix the connectivity");
  }
  return static_cast<index_t>(v - 1);
}

}  // namespace

TetMesh parse_netgen(std::string_view data, const std::string& file, MeshSourceInfo& info) {
  LineReader lr(data, file);
  TetMesh m;
  m.source = file;
  if (!lr.next_line()) {
    throw_data_error("empty", file, 1, "the file is empty (or blank); expected the node count on line 1");
  }
  if (lr.tokens().size() != 1) {
    throw_data_error("bad-format", file, lr.line(),
                     "expected the node count alone on the first line, found " + std::to_string(lr.tokens().size()) +
                         " values; is this a Netgen neutral .mesh file?");
  }
  const long long nn = parse_count(lr.tokens()[0], file, lr.line(), "node count", lr.remaining_bytes(), kMinNodeBytes);
  m.nodes.resize(static_cast<Eigen::Index>(nn), 3);
  info.node_line.resize(static_cast<std::size_t>(nn));
  for (long long i = 0; i < nn; ++i) {
    require_record(lr, i, nn, 3, "nodes", "x y z");
    for (int k = 0; k < 3; ++k) {
      double v;
      const std::string_view tok = lr.tokens()[static_cast<std::size_t>(k)];
      if (!fast_double(tok, v))
        v = parse_coordinate(tok, file, lr.line(), "coordinate of node " + std::to_string(i + 1));
      m.nodes(static_cast<Eigen::Index>(i), k) = v;
    }
    info.node_line[static_cast<std::size_t>(i)] = lr.line();
  }
  const long long ne = read_count_line(lr, "tet count", "tetrahedra", kMinTetBytes);
  m.tets.resize(static_cast<Eigen::Index>(ne), 4);
  m.tet_domain.resize(static_cast<std::size_t>(ne));
  info.tet_line.resize(static_cast<std::size_t>(ne));
  for (long long e = 0; e < ne; ++e) {
    require_record(lr, e, ne, 5, "tets", "domain i1 i2 i3 i4");
    const auto& t = lr.tokens();
    long long d;
    if (!fast_int(t[0], d)) d = parse_int(t[0], file, lr.line(), "sub-domain id of tet " + std::to_string(e + 1));
    m.tet_domain[static_cast<std::size_t>(e)] = static_cast<int>(d);
    for (int k = 0; k < 4; ++k) {
      long long v;
      const std::string_view tok = t[static_cast<std::size_t>(k + 1)];
      m.tets(static_cast<Eigen::Index>(e), k) = fast_int(tok, v) && v >= 1 && v <= nn
                                                    ? static_cast<index_t>(v - 1)
                                                    : node_index(tok, lr, nn, ("tet " + std::to_string(e + 1)).c_str());
    }
    info.tet_line[static_cast<std::size_t>(e)] = lr.line();
  }
  const long long nf = read_count_line(lr, "boundary-triangle count", "boundary triangles", kMinTriBytes);
  m.file_triangles.resize(static_cast<Eigen::Index>(nf), 3);
  for (long long f = 0; f < nf; ++f) {
    require_record(lr, f, nf, 4, "boundary triangles", "boundary-id j1 j2 j3");
    const auto& t = lr.tokens();
    (void)parse_int(t[0], file, lr.line(), "boundary id of triangle " + std::to_string(f + 1));
    for (int k = 0; k < 3; ++k) {
      m.file_triangles(static_cast<Eigen::Index>(f), k) =
          node_index(t[static_cast<std::size_t>(k + 1)], lr, nn, ("triangle " + std::to_string(f + 1)).c_str());
    }
  }
  if (lr.next_line()) {
    throw_data_error("trailing-garbage", file, lr.line(),
                     "unexpected content after the last of the " + std::to_string(nf) +
                         " boundary triangles; remove it or fix the counts");
  }
  m.reset_input_ids();
  return m;
}

}  // namespace cf::io_detail
