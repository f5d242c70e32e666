// Medit / INRIA ASCII .mesh reader (libMeshb keyword format):
//   MeshVersionFormatted 1|2   Dimension 3
//   Vertices n     then n records  x y z ref
//   Tetrahedra n   then n records  i1 i2 i3 i4 ref   (1-based)
//   Triangles n    then n records  j1 j2 j3 ref      (1-based; boundary and interfaces)
//   End
// Free format (tokens may span lines), '#' starts a comment, keywords case-insensitive.
// Other known sections are skipped by their fixed record size; 3D elements other than
// linear tets (Hexahedra, Prisms, Pyramids, ...) with a non-zero count are "unsupported".
#include <array>
#include <string>

#include "host/io/io_detail.hpp"

namespace cf::io_detail {

namespace {

struct SkipSection {
  const char* name;
  int tokens_per_record;  ///< tokens per record (ints/reals incl. ref)
  bool volume_element;    ///< a 3D element we cannot represent
};
// Record sizes from the libMeshb keyword table.
constexpr SkipSection kSkip[] = {
    {"edges", 3, false},
    {"corners", 1, false},
    {"ridges", 1, false},
    {"requiredvertices", 1, false},
    {"requirededges", 1, false},
    {"requiredtriangles", 1, false},
    {"requiredtetrahedra", 1, false},
    {"quadrilaterals", 5, false},
    {"requiredquadrilaterals", 1, false},
    {"normals", 3, false},
    {"normalatvertices", 2, false},
    {"normalattrianglevertices", 3, false},
    {"tangents", 3, false},
    {"tangentatvertices", 2, false},
    {"tangentatedges", 3, false},
    {"hexahedra", 9, true},
    {"prisms", 7, true},
    {"pyramids", 6, true},
    {"tetrahedraP2", 11, true},
};

struct Tok {
  TokenReader& tr;
  std::string_view cur;
  bool next() { return tr.next(cur); }
  void need(const char* what) {
    if (!tr.next(cur)) {
      throw_data_error("truncated", tr.file(), tr.position_line(),
                       std::string("file ends where ") + what + " was expected");
    }
  }
};

}  // namespace

TetMesh parse_medit(std::string_view data, const std::string& file, MeshSourceInfo& info) {
  TokenReader tr(data, file, '#');
  Tok t{tr, {}};
  TetMesh m;
  m.source = file;
  if (!t.next()) throw_data_error("empty", file, 1, "the file is empty; expected 'MeshVersionFormatted'");
  if (to_lower(t.cur) != "meshversionformatted") {
    throw_data_error("bad-format", file, tr.line(), "expected 'MeshVersionFormatted' as the first keyword");
  }
  t.need("the mesh version");
  const long long version = parse_int(t.cur, file, tr.line(), "MeshVersionFormatted");
  if (version < 1 || version > 4) {
    throw_data_error("unsupported", file, tr.line(),
                     "MeshVersionFormatted " + std::to_string(version) + " is not 1..4");
  }
  long end_line = 0;
  bool have_dim = false, have_vertices = false, have_tets = false, have_tris = false, ended = false;
  long long nv = 0;
  std::vector<std::array<index_t, 3>> tris;
  std::vector<long> tri_line;
  while (t.next()) {
    const std::string kw = to_lower(t.cur);
    const long kw_line = tr.line();
    if (kw == "end") {
      ended = true;
      end_line = kw_line;
      break;
    }
    if (kw == "dimension") {
      t.need("the dimension");
      long long d = parse_int(t.cur, file, tr.line(), "Dimension");
      if (d != 3) {
        throw_data_error("unsupported", file, tr.line(),
                         "Dimension " + std::to_string(d) + ": only 3D tet meshes are supported");
      }
      have_dim = true;
      continue;
    }
    if (kw == "vertices" || kw == "tetrahedra" || kw == "triangles") {
      if (!have_dim) {
        throw_data_error(
            "bad-format", file, kw_line,
            "section '" + std::string(t.cur) + "' before 'Dimension 3'; add 'Dimension 3' after the version");
      }
      bool& seen = kw == "vertices" ? have_vertices : kw == "tetrahedra" ? have_tets : have_tris;
      if (seen) throw_data_error("bad-format", file, kw_line, "second '" + std::string(t.cur) + "' section");
      seen = true;
      if ((kw != "vertices") && !have_vertices) {
        throw_data_error("bad-format", file, kw_line,
                         "section '" + std::string(t.cur) + "' before 'Vertices'; element ids need the vertices first");
      }
      t.need("the record count");
      const std::size_t per = kw == "vertices" ? 4 : kw == "tetrahedra" ? 5 : 4;
      const long long n = parse_count(t.cur, file, tr.line(), kw + " count", tr.remaining_bytes(), per * 2);
      if (kw == "vertices") {
        nv = n;
        m.nodes.resize(static_cast<Eigen::Index>(n), 3);
        info.node_line.resize(static_cast<std::size_t>(n));
        for (long long i = 0; i < n; ++i) {
          for (int k = 0; k < 4; ++k) {
            t.need(("vertex " + std::to_string(i + 1) + " of " + std::to_string(n)).c_str());
            if (k == 0) info.node_line[static_cast<std::size_t>(i)] = tr.line();
            if (k < 3) {
              m.nodes(static_cast<Eigen::Index>(i), k) =
                  parse_coordinate(t.cur, file, tr.line(), "coordinate of vertex " + std::to_string(i + 1));
            } else {
              (void)parse_int(t.cur, file, tr.line(), "reference of vertex " + std::to_string(i + 1));
            }
          }
        }
      } else {
        const int nidx = kw == "tetrahedra" ? 4 : 3;
        const char* what = kw == "tetrahedra" ? "tetrahedron " : "triangle ";
        if (kw == "tetrahedra") {
          m.tets.resize(static_cast<Eigen::Index>(n), 4);
          m.tet_domain.resize(static_cast<std::size_t>(n));
          info.tet_line.resize(static_cast<std::size_t>(n));
        } else {
          tris.resize(static_cast<std::size_t>(n));
        }
        for (long long i = 0; i < n; ++i) {
          for (int k = 0; k <= nidx; ++k) {
            const std::string w = what + std::to_string(i + 1);
            t.need((w + " of " + std::to_string(n)).c_str());
            if (k == 0 && nidx == 4) info.tet_line[static_cast<std::size_t>(i)] = tr.line();
            const long long v = parse_int(t.cur, file, tr.line(), k < nidx ? "node id of " + w : "reference of " + w);
            if (k == nidx) {
              if (nidx == 4) m.tet_domain[static_cast<std::size_t>(i)] = static_cast<int>(v);
              continue;
            }
            if (v < 1 || v > nv) {
              throw_data_error("index-range", file, tr.line(),
                               w + " refers to vertex " + std::to_string(v) + " but vertex ids run from 1 to " +
                                   std::to_string(nv) + "; fix the connectivity");
            }
            if (nidx == 4)
              m.tets(static_cast<Eigen::Index>(i), k) = static_cast<index_t>(v - 1);
            else
              tris[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] = static_cast<index_t>(v - 1);
          }
        }
      }
      continue;
    }
    const SkipSection* skip = nullptr;
    for (const auto& s : kSkip)
      if (kw == to_lower(s.name)) skip = &s;
    if (!skip) {
      throw_data_error("bad-format", file, kw_line,
                       "unknown keyword '" + std::string(t.cur) +
                           "'; expected Vertices, Tetrahedra, Triangles, End or another Medit section");
    }
    const std::string section(t.cur);
    t.need("the record count");
    const long long n = parse_count(t.cur, file, tr.line(), std::string(skip->name) + " count", tr.remaining_bytes(),
                                    static_cast<std::size_t>(skip->tokens_per_record) * 2);
    if (skip->volume_element && n > 0) {
      throw_data_error("unsupported", file, kw_line,
                       std::to_string(n) + " " + section +
                           ": cortexfold needs a pure linear-tetrahedron mesh; re-mesh with tets only");
    }
    for (long long i = 0; i < n * skip->tokens_per_record; ++i) t.need("a section record");
  }
  if (ended) {
    std::string_view extra;
    if (tr.next(extra)) {
      throw_data_error("trailing-garbage", file, tr.line(), "content after 'End'; remove it");
    }
  }
  const long last = ended ? end_line : tr.position_line();
  if (!have_vertices) throw_data_error("bad-format", file, last, "no 'Vertices' section");
  if (!have_tets) throw_data_error("bad-format", file, last, "no 'Tetrahedra' section");
  m.file_triangles = drop_interface_triangles(m.tets, tris);
  m.reset_input_ids();
  return m;
}

}  // namespace cf::io_detail
