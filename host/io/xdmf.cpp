#include "host/io/xdmf.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "host/core/atomic_file.hpp"
#include "host/io/io_detail.hpp"

namespace cf {
namespace fs = std::filesystem;

namespace {

std::string g17(double t) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", t);
  return buf;
}

std::string data_item(const std::string& h5ref, const XdmfData& d, const std::string& indent) {
  std::string dims;
  for (std::size_t i = 0; i < d.dims.size(); ++i) dims += (i ? " " : "") + std::to_string(d.dims[i]);
  return indent + "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + (d.integer ? "Int" : "Float") +
         "\" Precision=\"" + (d.integer ? "4" : "8") + "\" Format=\"HDF\">" +
         io_detail::xml_escape(h5ref + ":" + d.dataset) + "</DataItem>\n";
}

}  // namespace

void write_xdmf(const fs::path& xdmf_path, const fs::path& h5_path, const std::vector<XdmfEntity>& entities,
                const std::string& comment) {
  for (const auto& e : entities) {
    if (e.times.size() != e.steps.size())
      throw std::invalid_argument("write_xdmf: entity " + e.name + " has " + std::to_string(e.times.size()) +
                                  " times for " + std::to_string(e.steps.size()) + " steps");
    for (std::size_t i = 1; i < e.times.size(); ++i)
      if (!(e.times[i] > e.times[i - 1]))
        throw std::invalid_argument("write_xdmf: entity " + e.name + ": times do not increase at step " +
                                    std::to_string(i));
  }
  const fs::path xdir = xdmf_path.parent_path().empty() ? fs::path(".") : xdmf_path.parent_path();
  std::error_code ec;
  const fs::path rel = fs::relative(fs::absolute(h5_path, ec), fs::absolute(xdir, ec), ec);
  const std::string h5ref = (ec || rel.empty()) ? fs::absolute(h5_path).string() : rel.string();

  std::string comment_text = comment;
  for (std::size_t p = comment_text.find("--"); p != std::string::npos; p = comment_text.find("--", p))
    comment_text.replace(p, 2, "- -");  // "--" may not appear inside an XML comment
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
    << "<!-- " << comment_text << " -->\n"
    << "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
    << "  <Domain>\n";
  for (const auto& e : entities) {
    if (e.steps.empty()) continue;
    const std::string name = io_detail::xml_escape(e.name);
    x << "    <Grid Name=\"" << name << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t i = 0; i < e.steps.size(); ++i) {
      const XdmfGrid& g = e.steps[i];
      const unsigned long long nel = g.topology.dims.empty() ? 0 : g.topology.dims[0];
      x << "      <Grid Name=\"" << name << "\" GridType=\"Uniform\">\n"
        << "        <Time Value=\"" << g17(e.times[i]) << "\"/>\n"
        << "        <Topology TopologyType=\"" << (g.tetrahedra ? "Tetrahedron" : "Triangle")
        << "\" NumberOfElements=\"" << nel << "\">\n"
        << data_item(h5ref, g.topology, "          ") << "        </Topology>\n"
        << "        <Geometry GeometryType=\"XYZ\">\n"
        << data_item(h5ref, g.geometry, "          ") << "        </Geometry>\n";
      for (const auto& a : g.attributes) {
        const bool vec = a.data.dims.size() == 2 && a.data.dims[1] == 3;
        x << "        <Attribute Name=\"" << io_detail::xml_escape(a.name) << "\" AttributeType=\""
          << (vec ? "Vector" : "Scalar") << "\" Center=\"" << (a.cell ? "Cell" : "Node") << "\">\n"
          << data_item(h5ref, a.data, "          ") << "        </Attribute>\n";
      }
      x << "      </Grid>\n";
    }
    x << "    </Grid>\n";
  }
  x << "  </Domain>\n</Xdmf>\n";
  const std::string text = x.str();
  write_file_atomically(xdmf_path, [&](std::ostream& os) { os << text; });
}

}  // namespace cf
