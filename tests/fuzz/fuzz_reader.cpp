// libFuzzer target for one cortexfold reader (the format is chosen at compile time by
// CF_FUZZ_FORMAT, see CMakeLists.txt). Each input is written to a per-process temporary file
// with the format's extension and read through the public API; cf::Error (the documented
// refusal of bad input) is the expected outcome, anything else (crash, sanitizer report,
// other exception) is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "host/core/error.hpp"
#include "host/io/freesurfer.hpp"
#include "host/io/mesh_io.hpp"
#include "host/io/surface_io.hpp"
#include "host/mesh/surface_mesh.hpp"

#define CF_FUZZ_NETGEN 1
#define CF_FUZZ_MEDIT 2
#define CF_FUZZ_GMSH 3
#define CF_FUZZ_VTU 4
#define CF_FUZZ_OFF 5
#define CF_FUZZ_STL 6
#define CF_FUZZ_PLY 7
#define CF_FUZZ_GIFTI 8
#define CF_FUZZ_FREESURFER 9
#define CF_FUZZ_FREESURFER_MORPH 10

namespace {

const char* extension() {
  switch (CF_FUZZ_FORMAT) {
    case CF_FUZZ_NETGEN:
    case CF_FUZZ_MEDIT:
      return ".mesh";
    case CF_FUZZ_GMSH:
      return ".msh";
    case CF_FUZZ_VTU:
      return ".vtu";
    case CF_FUZZ_OFF:
      return ".off";
    case CF_FUZZ_STL:
      return ".stl";
    case CF_FUZZ_PLY:
      return ".ply";
    case CF_FUZZ_FREESURFER:
      return ".pial";  // FreeSurfer names have no format extension
    case CF_FUZZ_FREESURFER_MORPH:
      return ".curv";
    default:
      return ".gii";
  }
}

void read_one(const std::string& path) {
  switch (CF_FUZZ_FORMAT) {
    case CF_FUZZ_NETGEN:
    case CF_FUZZ_MEDIT:
    case CF_FUZZ_GMSH:
    case CF_FUZZ_VTU: {
      const cf::MeshFormat f = CF_FUZZ_FORMAT == CF_FUZZ_NETGEN  ? cf::MeshFormat::Netgen
                               : CF_FUZZ_FORMAT == CF_FUZZ_MEDIT ? cf::MeshFormat::Medit
                               : CF_FUZZ_FORMAT == CF_FUZZ_GMSH  ? cf::MeshFormat::Gmsh
                                                                 : cf::MeshFormat::Vtu;
      cf::TetMesh m = cf::read_tet_mesh(path, f);
      cf::validate_tet_mesh(m);
      (void)cf::extract_surface(m);
      break;
    }
    case CF_FUZZ_FREESURFER: {
      // The dispatch by magic number, then the parser itself on any bytes.
      cf::SurfaceMetadata meta;
      try {
        (void)cf::read_surface(path, &meta);
      } catch (const cf::Error&) {
      }
      (void)cf::read_freesurfer_surface(path, &meta);
      break;
    }
    case CF_FUZZ_FREESURFER_MORPH:
      (void)cf::read_freesurfer_morph(path);
      break;
    default:
      (void)cf::read_surface(path);
  }
}

// The per-process input file, removed when the fuzzer exits.
struct InputFile {
  std::string path = "/tmp/cortexfold-fuzz-" + std::to_string(::getpid()) + extension();
  ~InputFile() { std::remove(path.c_str()); }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const InputFile input;
  const std::string& path = input.path;
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    if (size > 0) std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());  // fuzzing nothing is no pass
    std::abort();
  }
  try {
    read_one(path);
  } catch (const cf::Error&) {
    // documented refusal of bad input
  }
  return 0;
}
