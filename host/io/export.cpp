#include "host/io/export.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"
#include "host/io/surface_formats.hpp"
#include "host/io/vtu.hpp"

namespace cf {
namespace fs = std::filesystem;

namespace {

struct FormatName {
  ExportFormat format;
  const char* name;
};
constexpr FormatName kFormats[] = {{ExportFormat::Gifti, "gifti"},
                                   {ExportFormat::Vtu, "vtu"},
                                   {ExportFormat::Off, "off"},
                                   {ExportFormat::Stl, "stl"},
                                   {ExportFormat::Xdmf, "xdmf"}};

}  // namespace

const char* export_format_name(ExportFormat f) {
  for (const auto& k : kFormats)
    if (k.format == f) return k.name;
  return "?";
}

std::vector<ExportFormat> parse_export_formats(const std::string& list, const std::string& option) {
  std::vector<ExportFormat> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    item = b == std::string::npos ? std::string() : item.substr(b, e - b + 1);
    std::transform(item.begin(), item.end(), item.begin(), [](unsigned char ch) { return std::tolower(ch); });
    const auto* k =
        std::find_if(std::begin(kFormats), std::end(kFormats), [&](const FormatName& n) { return item == n.name; });
    if (k == std::end(kFormats))
      throw UsageError(option + " '" + list + "': unknown format '" + item +
                       "'; give a comma-separated list of gifti, vtu, off, stl, xdmf");
    if (std::find(out.begin(), out.end(), k->format) == out.end()) out.push_back(k->format);
  }
  if (out.empty()) throw UsageError(option + " is empty; give gifti, vtu, off, stl and/or xdmf");
  return out;
}

fs::path export_file(const fs::path& dir, const std::string& stem, std::int64_t step, const std::string& ext) {
  return dir / (stem + "_step" + std::to_string(step) + ext);
}

std::vector<fs::path> export_files(const fs::path& dir, const std::string& stem, std::int64_t step, ExportFormat fmt,
                                   bool with_textures, bool with_sphere) {
  switch (fmt) {
    case ExportFormat::Gifti: {
      std::vector<fs::path> out{export_file(dir, stem, step, ".surf.gii")};
      if (with_textures) out.push_back(export_file(dir, stem, step, ".shape.gii"));
      if (with_sphere) out.push_back(export_file(dir, stem, step, ".sphere.surf.gii"));
      return out;
    }
    case ExportFormat::Vtu:
      return {export_file(dir, stem, step, ".vtu")};
    case ExportFormat::Off:
      return {export_file(dir, stem, step, ".off")};
    case ExportFormat::Stl:
      return {export_file(dir, stem, step, ".stl")};
    case ExportFormat::Xdmf:
      break;
  }
  return {};
}

std::vector<fs::path> write_export_frame(const ExportFrame& fr, ExportFormat fmt, const fs::path& dir,
                                         const std::string& stem) {
  const bool with_sphere = fr.sphere.rows() > 0;
  const std::vector<fs::path> files = export_files(dir, stem, fr.step, fmt, !fr.textures.empty(), with_sphere);
  switch (fmt) {
    case ExportFormat::Gifti: {
      // Float32 positions: what FreeSurfer and Connectome Workbench write and read.
      GiftiSurfaceOptions so;
      so.precision = GiftiPrecision::Float32;
      so.structure = fr.gifti.structure;
      so.structure_secondary = fr.gifti.structure_secondary;
      so.geometric_type = GiftiGeometricType::Anatomical;
      write_gifti_surface(fr.surface, files[0].string(), so);
      if (!fr.textures.empty()) {
        GiftiTextureOptions to;
        to.structure = fr.gifti.structure;
        to.intents = fr.intents;
        write_gifti_textures(fr.textures, files[1].string(), to);
      }
      if (with_sphere) {
        if (fr.sphere.rows() != fr.surface.V.rows())
          throw std::invalid_argument("export: the sphere map has " + std::to_string(fr.sphere.rows()) +
                                      " rows, the surface " + std::to_string(fr.surface.V.rows()) + " vertices");
        SurfaceMesh sphere;
        sphere.V = fr.sphere;
        sphere.F = fr.surface.F;
        so.geometric_type = GiftiGeometricType::Spherical;
        write_gifti_surface(sphere, files.back().string(), so);
      }
      break;
    }
    case ExportFormat::Vtu:
      write_surface_vtu_binary(fr.surface, files[0].string(), fr.textures, fr.vectors);
      break;
    case ExportFormat::Off:
    case ExportFormat::Stl:
      write_surface(fr.surface, files[0].string());
      break;
    case ExportFormat::Xdmf:
      break;
  }
  return files;
}

fs::path export_volume_file(const fs::path& dir, const std::string& stem, std::int64_t step) {
  return export_file(dir, stem, step, ".volume.vtu");
}

fs::path write_export_volume(const ExportVolumeFrame& fr, const fs::path& dir, const std::string& stem) {
  const fs::path file = export_volume_file(dir, stem, fr.step);
  write_vtu(fr.mesh, file.string(), VtuEncoding::Base64, fr.point_data, fr.cell_data);
  return file;
}

void write_pvd(const fs::path& pvd, const std::vector<std::pair<double, fs::path>>& series) {
  const fs::path dir = pvd.parent_path().empty() ? fs::path(".") : pvd.parent_path();
  std::string out =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const auto& [t, file] : series) {
    std::error_code ec;
    fs::path rel = fs::relative(fs::absolute(file, ec), fs::absolute(dir, ec), ec);
    if (ec || rel.empty()) rel = fs::absolute(file);
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", t);
    std::string name = rel.generic_string();
    std::string esc;
    for (char c : name) esc += c == '&' ? std::string("&amp;") : c == '"' ? std::string("&quot;") : std::string(1, c);
    out += std::string("    <DataSet timestep=\"") + buf + "\" group=\"\" part=\"0\" file=\"" + esc + "\"/>\n";
  }
  out += "  </Collection>\n</VTKFile>\n";
  write_file_atomically(pvd, [&](std::ostream& os) { os << out; });
}

}  // namespace cf
