// Gmsh .msh ASCII reader, format versions 2.2 (2.0/2.1 read alike) and 4.1, as gmsh writes
// them. Sections other than $MeshFormat/$Nodes/$Elements are skipped. Element type 4
// (4-node tet) becomes a tet, type 2 (3-node triangle) a listed triangle; 0D/1D/2D elements
// of other types are ignored; other 3D elements are "unsupported" (the mesh would have holes).
// Node tags may be non-contiguous (both versions): they are mapped to 0-based positions.
// Binary .msh and version 4.0 are refused ("unsupported") with advice to re-export.
// Sub-domain id: v2 the first (physical) tag, v4 the entity tag of the element block.
#include <algorithm>
#include <array>
#include <string>

#include "host/io/io_detail.hpp"

namespace cf::io_detail {

namespace {

// Nodes per element type (gmsh's MElement numbering); 0 = unknown type.
int nodes_per_element(long long type) {
  static constexpr int kNodes[] = {0, 2,  3,  4,  4, 8,  6,  5,  3,  6,  9, 10, 27, 18, 14, 1,
                                   8, 20, 15, 13, 9, 10, 12, 15, 15, 21, 4, 5,  6,  20, 35, 56};
  if (type >= 1 && type < static_cast<long long>(std::size(kNodes))) return kNodes[type];
  if (type == 92) return 64;
  if (type == 93) return 125;
  return 0;
}
bool is_volume_type(long long type) {
  switch (type) {
    case 4:
    case 5:
    case 6:
    case 7:
    case 11:
    case 12:
    case 13:
    case 14:
    case 17:
    case 18:
    case 19:
    case 29:
    case 30:
    case 31:
    case 92:
    case 93:
      return true;
    default:
      return false;
  }
}

class TagMap {
 public:
  void add(long long tag, index_t idx) { pairs_.emplace_back(tag, idx); }
  void finish(const std::string& file, const std::vector<long>& lines) {
    std::sort(pairs_.begin(), pairs_.end());
    for (std::size_t i = 1; i < pairs_.size(); ++i) {
      if (pairs_[i].first == pairs_[i - 1].first) {
        throw_data_error("bad-format", file, lines[static_cast<std::size_t>(pairs_[i].second)],
                         "node tag " + std::to_string(pairs_[i].first) + " is defined twice; node tags must be unique");
      }
    }
  }
  index_t find(long long tag) const {
    auto it = std::lower_bound(pairs_.begin(), pairs_.end(), std::pair<long long, index_t>(tag, -1));
    if (it == pairs_.end() || it->first != tag) return kInvalidIndex;
    return it->second;
  }

 private:
  std::vector<std::pair<long long, index_t>> pairs_;
};

struct Builder {
  std::vector<double> xyz;
  std::vector<long> node_line;
  std::vector<long long> node_tag;
  TagMap tags;
  std::vector<std::array<index_t, 4>> tets;
  std::vector<int> dom;
  std::vector<long> tet_line;
  std::vector<long long> tet_tag;
  std::vector<std::array<index_t, 3>> tris;
};

void need_line(LineReader& lr, const char* what) {
  if (!lr.next_line()) {
    throw_data_error("truncated", lr.file(), lr.line(), std::string("file ends where ") + what + " was expected");
  }
}
void need_tokens(LineReader& lr, std::size_t n, const char* layout, bool at_least = false) {
  const std::size_t have = lr.tokens().size();
  if (at_least ? have < n : have != n) {
    const bool section_end = have >= 1 && !lr.tokens()[0].empty() && lr.tokens()[0][0] == '$';
    throw_data_error(section_end ? "count-mismatch" : "bad-format", lr.file(), lr.line(),
                     "expected " + std::string(at_least ? "at least " : "") + std::to_string(n) + " values (" + layout +
                         "), found " + std::to_string(have) +
                         (section_end ? " (section ends early: the declared count is larger than the records)" : ""));
  }
}
void expect_end(LineReader& lr, const char* end_tag) {
  need_line(lr, end_tag);
  if (lr.tokens().size() != 1 || lr.tokens()[0] != end_tag) {
    throw_data_error(
        "count-mismatch", lr.file(), lr.line(),
        std::string("expected ") + end_tag + " here; the section has more records than its header declares");
  }
}

index_t map_node(const Builder& b, long long tag, LineReader& lr, long long elem_tag) {
  index_t i = b.tags.find(tag);
  if (i == kInvalidIndex) {
    throw_data_error("index-range", lr.file(), lr.line(),
                     "element " + std::to_string(elem_tag) + " refers to node tag " + std::to_string(tag) +
                         ", which $Nodes does not define; fix the connectivity");
  }
  return i;
}

void add_element(Builder& b, long long type, long long etag, int domain, const std::vector<long long>& nodes,
                 LineReader& lr) {
  if (type == 4) {
    std::array<index_t, 4> t{};
    for (int k = 0; k < 4; ++k)
      t[static_cast<std::size_t>(k)] = map_node(b, nodes[static_cast<std::size_t>(k)], lr, etag);
    b.tets.push_back(t);
    b.dom.push_back(domain);
    b.tet_line.push_back(lr.line());
    b.tet_tag.push_back(etag);
  } else if (type == 2) {
    std::array<index_t, 3> t{};
    for (int k = 0; k < 3; ++k)
      t[static_cast<std::size_t>(k)] = map_node(b, nodes[static_cast<std::size_t>(k)], lr, etag);
    b.tris.push_back(t);
  } else if (is_volume_type(type)) {
    throw_data_error("unsupported", lr.file(), lr.line(),
                     "element " + std::to_string(etag) + " has gmsh type " + std::to_string(type) +
                         " (a 3D element other than the 4-node tet); cortexfold needs a pure linear-tet mesh: "
                         "re-mesh with tets only (gmsh -3 -order 1)");
  }
}

void read_nodes_v2(LineReader& lr, Builder& b) {
  need_line(lr, "the node count");
  need_tokens(lr, 1, "number of nodes");
  const long long n = parse_count(lr.tokens()[0], lr.file(), lr.line(), "node count", lr.remaining_bytes(), 8);
  b.xyz.reserve(static_cast<std::size_t>(n) * 3);
  for (long long i = 0; i < n; ++i) {
    need_line(lr, "a node record");
    need_tokens(lr, 4, "node-tag x y z");
    const auto& t = lr.tokens();
    const long long tag = parse_int(t[0], lr.file(), lr.line(), "node tag");
    b.tags.add(tag, static_cast<index_t>(i));
    b.node_tag.push_back(tag);
    for (int k = 1; k <= 3; ++k)
      b.xyz.push_back(parse_coordinate(t[static_cast<std::size_t>(k)], lr.file(), lr.line(),
                                       "coordinate of node tag " + std::to_string(tag)));
    b.node_line.push_back(lr.line());
  }
  expect_end(lr, "$EndNodes");
  b.tags.finish(lr.file(), b.node_line);
}

void read_elements_v2(LineReader& lr, Builder& b) {
  need_line(lr, "the element count");
  need_tokens(lr, 1, "number of elements");
  const long long n = parse_count(lr.tokens()[0], lr.file(), lr.line(), "element count", lr.remaining_bytes(), 8);
  std::vector<long long> nodes;
  for (long long i = 0; i < n; ++i) {
    need_line(lr, "an element record");
    need_tokens(lr, 3, "elm-number elm-type number-of-tags ...", true);
    const auto& t = lr.tokens();
    const long long etag = parse_int(t[0], lr.file(), lr.line(), "element number");
    const long long type = parse_int(t[1], lr.file(), lr.line(), "element type");
    const long long ntags = parse_int(t[2], lr.file(), lr.line(), "number of tags");
    const int nn = nodes_per_element(type);
    if (nn == 0) {
      throw_data_error("unsupported", lr.file(), lr.line(), "unknown gmsh element type " + std::to_string(type));
    }
    if (ntags < 0 || ntags > 64 || t.size() != static_cast<std::size_t>(3 + ntags + nn)) {
      throw_data_error("bad-format", lr.file(), lr.line(),
                       "element " + std::to_string(etag) + " of type " + std::to_string(type) + " with " +
                           std::to_string(ntags) + " tags needs " + std::to_string(3 + ntags + nn) + " values, found " +
                           std::to_string(t.size()));
    }
    int domain = 1;
    if (ntags >= 1) domain = static_cast<int>(parse_int(t[3], lr.file(), lr.line(), "physical tag"));
    nodes.clear();
    for (int k = 0; k < nn; ++k)
      nodes.push_back(parse_int(t[static_cast<std::size_t>(3 + ntags + k)], lr.file(), lr.line(), "node tag"));
    add_element(b, type, etag, domain, nodes, lr);
  }
  expect_end(lr, "$EndElements");
}

void read_nodes_v41(LineReader& lr, Builder& b) {
  need_line(lr, "the $Nodes header");
  need_tokens(lr, 4, "numEntityBlocks numNodes minNodeTag maxNodeTag");
  const auto& h = lr.tokens();
  const long long n = parse_count(h[1], lr.file(), lr.line(), "node count", lr.remaining_bytes(), 8);
  const long long nblocks = parse_count(h[0], lr.file(), lr.line(), "entity block count", lr.remaining_bytes(), 8);
  b.xyz.reserve(static_cast<std::size_t>(n) * 3);
  long long total = 0;
  for (long long blk = 0; blk < nblocks; ++blk) {
    need_line(lr, "a node entity block header");
    need_tokens(lr, 4, "entityDim entityTag parametric numNodesInBlock");
    const auto& t = lr.tokens();
    const long long dim = parse_int(t[0], lr.file(), lr.line(), "entity dimension");
    const long long parametric = parse_int(t[2], lr.file(), lr.line(), "parametric flag");
    const long long nb = parse_count(t[3], lr.file(), lr.line(), "nodes in block", lr.remaining_bytes(), 4);
    if (total + nb > n) {
      throw_data_error("count-mismatch", lr.file(), lr.line(),
                       "node blocks hold more than the " + std::to_string(n) + " nodes the $Nodes header declares");
    }
    const std::size_t first = b.node_tag.size();
    for (long long i = 0; i < nb; ++i) {
      need_line(lr, "a node tag");
      need_tokens(lr, 1, "node tag");
      const long long tag = parse_int(lr.tokens()[0], lr.file(), lr.line(), "node tag");
      b.tags.add(tag, static_cast<index_t>(total + i));
      b.node_tag.push_back(tag);
    }
    const std::size_t ncoord = 3 + (parametric ? static_cast<std::size_t>(std::max<long long>(0, dim)) : 0);
    for (long long i = 0; i < nb; ++i) {
      need_line(lr, "node coordinates");
      need_tokens(lr, ncoord, parametric ? "x y z u [v [w]]" : "x y z");
      const long long tag = b.node_tag[first + static_cast<std::size_t>(i)];
      for (int k = 0; k < 3; ++k)
        b.xyz.push_back(parse_coordinate(lr.tokens()[static_cast<std::size_t>(k)], lr.file(), lr.line(),
                                         "coordinate of node tag " + std::to_string(tag)));
      b.node_line.push_back(lr.line());
    }
    total += nb;
  }
  if (total != n) {
    throw_data_error(
        "count-mismatch", lr.file(), lr.line(),
        "the $Nodes header declares " + std::to_string(n) + " nodes but its blocks hold " + std::to_string(total));
  }
  expect_end(lr, "$EndNodes");
  b.tags.finish(lr.file(), b.node_line);
}

void read_elements_v41(LineReader& lr, Builder& b) {
  need_line(lr, "the $Elements header");
  need_tokens(lr, 4, "numEntityBlocks numElements minElementTag maxElementTag");
  const auto& h = lr.tokens();
  const long long n = parse_count(h[1], lr.file(), lr.line(), "element count", lr.remaining_bytes(), 4);
  const long long nblocks = parse_count(h[0], lr.file(), lr.line(), "entity block count", lr.remaining_bytes(), 8);
  long long total = 0;
  std::vector<long long> nodes;
  for (long long blk = 0; blk < nblocks; ++blk) {
    need_line(lr, "an element entity block header");
    need_tokens(lr, 4, "entityDim entityTag elementType numElementsInBlock");
    const auto& t = lr.tokens();
    const long long etag_entity = parse_int(t[1], lr.file(), lr.line(), "entity tag");
    const long long type = parse_int(t[2], lr.file(), lr.line(), "element type");
    const long long nb = parse_count(t[3], lr.file(), lr.line(), "elements in block", lr.remaining_bytes(), 4);
    const int nn = nodes_per_element(type);
    if (nn == 0)
      throw_data_error("unsupported", lr.file(), lr.line(), "unknown gmsh element type " + std::to_string(type));
    if (total + nb > n) {
      throw_data_error(
          "count-mismatch", lr.file(), lr.line(),
          "element blocks hold more than the " + std::to_string(n) + " elements the $Elements header declares");
    }
    for (long long i = 0; i < nb; ++i) {
      need_line(lr, "an element record");
      need_tokens(lr, static_cast<std::size_t>(1 + nn), "element-tag node-tags...");
      const auto& e = lr.tokens();
      const long long etag = parse_int(e[0], lr.file(), lr.line(), "element tag");
      nodes.clear();
      for (int k = 0; k < nn; ++k)
        nodes.push_back(parse_int(e[static_cast<std::size_t>(1 + k)], lr.file(), lr.line(), "node tag"));
      add_element(b, type, etag, static_cast<int>(etag_entity), nodes, lr);
    }
    total += nb;
  }
  if (total != n) {
    throw_data_error("count-mismatch", lr.file(), lr.line(),
                     "the $Elements header declares " + std::to_string(n) + " elements but its blocks hold " +
                         std::to_string(total));
  }
  expect_end(lr, "$EndElements");
}

}  // namespace

TetMesh parse_gmsh(std::string_view data, const std::string& file, MeshSourceInfo& info) {
  LineReader lr(data, file);
  if (!lr.next_line()) throw_data_error("empty", file, 1, "the file is empty; expected $MeshFormat");
  if (lr.tokens()[0] != "$MeshFormat") {
    throw_data_error("bad-format", file, lr.line(),
                     "expected '$MeshFormat' on the first line; is this a gmsh .msh file?");
  }
  need_line(lr, "the format line 'version file-type data-size'");
  need_tokens(lr, 3, "version file-type data-size");
  const std::string ver(lr.tokens()[0]);
  const long long ftype = parse_int(lr.tokens()[1], file, lr.line(), "file-type");
  if (ftype != 0) {
    throw_data_error("unsupported", file, lr.line(),
                     "binary .msh files are not supported; re-export as ASCII (gmsh: -format msh41 with "
                     "Mesh.Binary=0, or msh22)");
  }
  int major = 0;
  if (ver == "2" || ver == "2.0" || ver == "2.1" || ver == "2.2")
    major = 2;
  else if (ver == "4.1")
    major = 4;
  else {
    throw_data_error("unsupported", file, lr.line(),
                     "msh version " + ver + " is not supported; re-export as version 4.1 or 2.2 (ASCII)");
  }
  expect_end(lr, "$EndMeshFormat");
  Builder b;
  bool have_nodes = false, have_elements = false;
  while (lr.next_line()) {
    const std::string_view sec = lr.tokens()[0];
    const long sec_line = lr.line();
    if (sec.empty() || sec[0] != '$' || lr.tokens().size() != 1) {
      throw_data_error("trailing-garbage", file, lr.line(),
                       "expected a $Section line, found '" + std::string(lr.raw_line().substr(0, 40)) + "'");
    }
    if (sec == "$Nodes") {
      if (have_nodes) throw_data_error("bad-format", file, sec_line, "second $Nodes section");
      have_nodes = true;
      major == 2 ? read_nodes_v2(lr, b) : read_nodes_v41(lr, b);
    } else if (sec == "$Elements") {
      if (!have_nodes) throw_data_error("bad-format", file, sec_line, "$Elements before $Nodes");
      if (have_elements) throw_data_error("bad-format", file, sec_line, "second $Elements section");
      have_elements = true;
      major == 2 ? read_elements_v2(lr, b) : read_elements_v41(lr, b);
    } else {
      const std::string end = "$End" + std::string(sec.substr(1));
      bool found = false;
      while (lr.next_line()) {
        if (lr.tokens()[0] == end) {
          found = true;
          break;
        }
      }
      if (!found) {
        throw_data_error("truncated", file, sec_line, "section " + std::string(sec) + " has no " + end);
      }
    }
  }
  if (!have_nodes) throw_data_error("bad-format", file, lr.line(), "no $Nodes section");
  if (!have_elements) throw_data_error("bad-format", file, lr.line(), "no $Elements section");

  TetMesh m;
  m.source = file;
  const auto nn = static_cast<Eigen::Index>(b.xyz.size() / 3);
  m.nodes.resize(nn, 3);
  for (Eigen::Index i = 0; i < nn; ++i)
    for (int k = 0; k < 3; ++k) m.nodes(i, k) = b.xyz[static_cast<std::size_t>(3 * i + k)];
  m.tets.resize(static_cast<Eigen::Index>(b.tets.size()), 4);
  for (std::size_t e = 0; e < b.tets.size(); ++e)
    for (int k = 0; k < 4; ++k) m.tets(static_cast<Eigen::Index>(e), k) = b.tets[e][static_cast<std::size_t>(k)];
  m.tet_domain = std::move(b.dom);
  m.file_triangles = drop_interface_triangles(m.tets, b.tris);
  m.reset_input_ids();
  info.node_line = std::move(b.node_line);
  info.node_tag = std::move(b.node_tag);
  info.tet_line = std::move(b.tet_line);
  info.tet_tag = std::move(b.tet_tag);
  return m;
}

}  // namespace cf::io_detail
