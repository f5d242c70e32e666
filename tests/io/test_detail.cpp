// Unit tests of the I/O helpers: base64 (RFC 4648 test vectors), number parsing on long
// tokens, the XML scanner, and validate_tet_mesh on in-memory meshes (no file lines).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "host/core/error.hpp"
#include "host/io/io_detail.hpp"
#include "host/mesh/tet_mesh.hpp"

namespace cf {
namespace {

TEST(Base64, Rfc4648TestVectorsRoundTrip) {
  const std::pair<const char*, const char*> v[] = {{"", ""},
                                                   {"f", "Zg=="},
                                                   {"fo", "Zm8="},
                                                   {"foo", "Zm9v"},
                                                   {"foob", "Zm9vYg=="},
                                                   {"fooba", "Zm9vYmE="},
                                                   {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, enc] : v) {
    EXPECT_EQ(io_detail::base64_encode(plain, std::strlen(plain)), enc);
    EXPECT_EQ(io_detail::base64_decode(enc, "t", 1), plain);
  }
  EXPECT_EQ(io_detail::base64_decode("Zm9v\n  YmFy\r\n", "t", 1), "foobar");  // whitespace skipped
  std::string all(256, '\0');
  for (int i = 0; i < 256; ++i) all[static_cast<std::size_t>(i)] = static_cast<char>(i);
  EXPECT_EQ(io_detail::base64_decode(io_detail::base64_encode(all.data(), all.size()), "t", 1), all);
  try {
    (void)io_detail::base64_decode("Zm9v\nYm*y", "f.gii", 10);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), "bad-format");
    EXPECT_EQ(std::string(e.what()).rfind("f.gii:11: ", 0), 0u) << e.what();
  }
}

TEST(Numbers, LongTokensAndEdgeCases) {
  EXPECT_EQ(io_detail::parse_double("-10.085921345678901234", "f", 1, "x"), -10.085921345678901234);
  EXPECT_EQ(io_detail::parse_double("+1.5e-3", "f", 1, "x"), 1.5e-3);
  EXPECT_EQ(io_detail::parse_double("1e-320", "f", 1, "x"), 1e-320);  // subnormal underflow is a value
  EXPECT_TRUE(std::isinf(io_detail::parse_double("1e999", "f", 1, "x")));
  EXPECT_TRUE(std::isnan(io_detail::parse_double("nan", "f", 1, "x")));
  for (const char* bad : {"1.2.3", "", "1e", "0x10", "1,5", "--1", "+"}) {
    EXPECT_THROW((void)io_detail::parse_double(bad, "f", 1, "x"), DataError) << bad;
  }
  EXPECT_EQ(io_detail::parse_int("000000000000042", "f", 1, "n"), 42);
  EXPECT_THROW((void)io_detail::parse_int("4.0", "f", 1, "n"), DataError);
  try {
    (void)io_detail::parse_coordinate("inf", "g.mesh", 7, "coordinate");
    FAIL();
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), "nan-coordinate");
    EXPECT_EQ(std::string(e.what()).rfind("g.mesh:7: ", 0), 0u);
  }
}

TEST(Xml, ScannerHandlesDeclarationsCommentsEntitiesAndCdata) {
  const std::string doc =
      "<?xml version=\"1.0\"?>\n<!DOCTYPE X SYSTEM \"x.dtd\">\n<!-- c -->\n"
      "<A k='v&amp;w' n=\"1\">\n <B/>\n <C>text &lt;1&gt;<![CDATA[<raw>]]></C>\n</A>\n";
  const auto root = io_detail::parse_xml(doc, "d.xml");
  EXPECT_EQ(root.name, "A");
  EXPECT_EQ(*root.attr("k"), "v&w");
  EXPECT_EQ(root.line, 4);
  ASSERT_EQ(root.children.size(), 2u);
  EXPECT_EQ(root.children[1].text, "text <1><raw>");
  EXPECT_EQ(root.children[1].line, 6);
  EXPECT_THROW((void)io_detail::parse_xml("<A><B></A>", "d.xml"), DataError);
  EXPECT_THROW((void)io_detail::parse_xml("<A>", "d.xml"), DataError);
}

TetMesh two_tets() {
  TetMesh m;
  m.source = "memory";
  m.nodes.resize(5, 3);
  m.nodes << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.3, 0.3, -1;
  m.tets.resize(2, 4);
  m.tets << 0, 1, 2, 3, 0, 2, 1, 4;
  m.reset_input_ids();
  return m;
}

TEST(Validate, InMemoryMeshesNameTheElementWithoutALine) {
  TetMesh m = two_tets();
  EXPECT_EQ(validate_tet_mesh(m).reoriented, 0);
  EXPECT_EQ(m.tet_domain, (std::vector<int>{1, 1}));  // filled when absent

  TetMesh bad = two_tets();
  bad.tets(1, 3) = 5;
  try {
    validate_tet_mesh(bad);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), "index-range");
    EXPECT_EQ(std::string(e.what()).rfind("memory: tet 2 (1-based, file order) refers to node 6", 0), 0u) << e.what();
  }

  TetMesh unused = two_tets();
  unused.nodes.conservativeResize(6, 3);
  unused.nodes.row(5) << 9, 9, 9;
  unused.reset_input_ids();
  EXPECT_THROW(validate_tet_mesh(unused), DataError);
  ValidateOptions allow;
  allow.reject_unused_nodes = false;
  EXPECT_NO_THROW(validate_tet_mesh(unused, allow));

  TetMesh nanm = two_tets();
  nanm.nodes(2, 1) = std::nan("");
  try {
    validate_tet_mesh(nanm);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), "nan-coordinate");
    EXPECT_NE(std::string(e.what()).find("node 3 (1-based)"), std::string::npos);
  }

  TetMesh empty;
  empty.source = "memory";
  try {
    validate_tet_mesh(empty);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), "empty");
  }
}

TEST(Validate, SignedVolumeConvention) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0), d(0, 0, 1);
  EXPECT_DOUBLE_EQ(signed_tet_volume(a, b, c, d), 1.0 / 6);
  EXPECT_DOUBLE_EQ(signed_tet_volume(a, b, d, c), -1.0 / 6);
  EXPECT_DOUBLE_EQ(signed_tet_volume(a, 2 * b, 3 * c, 4 * d), 24.0 / 6);
}

}  // namespace
}  // namespace cf
