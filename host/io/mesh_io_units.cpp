#include "host/io/mesh_io_units.hpp"

#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"
#include "host/io/io_detail.hpp"

namespace cf {

namespace {

constexpr const char* kKey = "cortexfold-length-unit:";

bool known_unit(const std::string& u) { return u == "mm" || u == "m" || u == "um"; }

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot read " + path + " to record its length unit");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace

bool mesh_format_records_units(MeshFormat fmt) {
  return fmt == MeshFormat::Medit || fmt == MeshFormat::Gmsh || fmt == MeshFormat::Vtu;
}

bool record_mesh_units(const std::string& path, MeshFormat fmt, const std::string& units) {
  if (!known_unit(units)) throw std::invalid_argument("record_mesh_units: unit '" + units + "' is not mm, m or um");
  if (!mesh_format_records_units(fmt)) return false;
  const std::string text = read_all(path);
  std::string::size_type at = 0;
  std::string record;
  switch (fmt) {
    case MeshFormat::Medit:
      record = std::string("# ") + kKey + " " + units + "\n";
      break;
    case MeshFormat::Gmsh: {
      const auto p = text.find("$EndMeshFormat");
      if (p == std::string::npos) throw std::invalid_argument("record_mesh_units: " + path + " has no $EndMeshFormat");
      at = text.find('\n', p);
      at = at == std::string::npos ? text.size() : at + 1;
      record = std::string("$Comments\n") + kKey + " " + units + "\n$EndComments\n";
      break;
    }
    case MeshFormat::Vtu: {
      if (text.rfind("<?xml", 0) == 0) {
        at = text.find('\n');
        at = at == std::string::npos ? text.size() : at + 1;
      }
      record = std::string("<!-- ") + kKey + " " + units + " -->\n";
      break;
    }
    default:
      return false;
  }
  write_file_atomically(path, [&](std::ostream& os) {
    os.write(text.data(), static_cast<std::streamsize>(at));
    os << record;
    os.write(text.data() + at, static_cast<std::streamsize>(text.size() - at));
  });
  return true;
}

std::string mesh_file_units(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::string head(64 * 1024, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  const auto p = head.find(kKey);
  if (p == std::string::npos) return "";
  std::istringstream rest(head.substr(p + std::char_traits<char>::length(kKey)));
  std::string unit;
  rest >> unit;
  if (!known_unit(unit)) {
    const long line = 1 + static_cast<long>(std::count(head.begin(), head.begin() + static_cast<long>(p), '\n'));
    throw DataError("bad-format", path + ":" + std::to_string(line) + ": " + kKey + " '" + unit +
                                      "' is not a length unit cortexfold knows; write mm, m or um (or remove the "
                                      "line and give simulate --input-units)");
  }
  return unit;
}

}  // namespace cf
