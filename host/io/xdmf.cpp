#include "host/io/xdmf.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "host/core/atomic_file.hpp"
#include "host/io/io_detail.hpp"
#include "host/io/xdmf_physical.hpp"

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

std::string xml_constant(double v, const std::string& indent) {
  return indent + "<DataItem Dimensions=\"1\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">" + g17(v) +
         "</DataItem>\n";
}

// Geometry "X_Y_Z": coordinate k = c_k + sum_j (s R_kj) x'_j, one Function per coordinate.
std::string input_frame_geometry(const std::string& h5ref, const XdmfData& geo, const XdmfInputFrame& fr,
                                 const std::string& indent) {
  if (geo.dims.size() != 2 || geo.dims[1] != 3)
    throw std::invalid_argument("write_xdmf_input_frame: geometry " + geo.dataset + " is not #points x 3");
  const std::string n = std::to_string(geo.dims[0]);
  const std::string in2 = indent + "  ", in3 = indent + "    ", in4 = indent + "      ";
  std::string out = indent + "<Geometry GeometryType=\"X_Y_Z\">\n";
  for (int k = 0; k < 3; ++k) {
    std::string expr = "$0", items = xml_constant(fr.center[static_cast<std::size_t>(k)], in3);
    int var = 1;
    for (int j = 0; j < 3; ++j) {
      const double coef = fr.scale * fr.rotation[static_cast<std::size_t>(3 * k + j)];
      if (coef == 0.0) continue;
      expr += "+$" + std::to_string(var) + "*$" + std::to_string(var + 1);
      var += 2;
      items += xml_constant(coef, in3);
      items += in3 + "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" + n + " 1\" Type=\"HyperSlab\">\n" + in4 +
               "<DataItem Dimensions=\"3 2\" NumberType=\"Int\" Format=\"XML\">0 " + std::to_string(j) + " 1 1 " + n +
               " 1</DataItem>\n" + data_item(h5ref, geo, in4) + in3 + "</DataItem>\n";
    }
    out += in2 + "<DataItem ItemType=\"Function\" Function=\"" + expr + "\" Dimensions=\"" + n + "\">" + "<!-- " +
           io_detail::xml_escape(h5ref + ":" + geo.dataset) + " -->\n" + items + in2 + "</DataItem>\n";
  }
  return out + indent + "</Geometry>\n";
}

void write_view(const fs::path& xdmf_path, const fs::path& h5_path, const std::vector<XdmfEntity>& entities,
                const std::string& comment, const XdmfInputFrame* frame) {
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
    << "<Xdmf Version=\"" << (frame ? "2.0" : "3.0") << "\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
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
        << data_item(h5ref, g.topology, "          ") << "        </Topology>\n";
      if (frame)
        x << input_frame_geometry(h5ref, g.geometry, *frame, "        ");
      else
        x << "        <Geometry GeometryType=\"XYZ\">\n"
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

}  // namespace

void write_xdmf(const fs::path& xdmf_path, const fs::path& h5_path, const std::vector<XdmfEntity>& entities,
                const std::string& comment) {
  write_view(xdmf_path, h5_path, entities, comment, nullptr);
}

XdmfInputFrame xdmf_input_frame(const Normalization& norm) {
  XdmfInputFrame fr;
  for (int i = 0; i < 3; ++i) {
    fr.center[static_cast<std::size_t>(i)] = norm.center(i);
    for (int j = 0; j < 3; ++j) fr.rotation[static_cast<std::size_t>(3 * i + j)] = norm.rotation(i, j);
  }
  fr.scale = norm.scale;
  return fr;
}

fs::path input_frame_xdmf_path(const fs::path& h5_path) {
  fs::path p = h5_path;
  return p.replace_extension(".physical.xdmf");
}

void write_xdmf_input_frame(const fs::path& xdmf_path, const fs::path& h5_path, const std::vector<XdmfEntity>& entities,
                            const std::string& comment, const XdmfInputFrame& frame) {
  write_view(xdmf_path, h5_path, entities, comment, &frame);
}

void write_result_sidecars(const fs::path& h5_path, const std::vector<XdmfEntity>& entities, const std::string& comment,
                           const Normalization& norm, const std::string& units, const std::string& input_file) {
  fs::path xdmf = h5_path;
  write_xdmf(xdmf.replace_extension(".xdmf"), h5_path, entities, comment);
  write_xdmf_input_frame(input_frame_xdmf_path(h5_path), h5_path, entities,
                         "positions in the input's units (" + units + ") and frame of " + input_file +
                             ": x = c + s R x' of the stored x'; " + comment,
                         xdmf_input_frame(norm));
}

}  // namespace cf
