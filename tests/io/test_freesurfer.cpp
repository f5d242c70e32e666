// FreeSurfer surfaces and morph files against the reference writer and reader (nibabel's
// freesurfer.io under /usr/bin/python3): nibabel's files read back bit-exactly, ours are read
// by nibabel equal, plus the checks nibabel does not make (vertex count against the surface,
// detection by magic number, the volume geometry carried).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "host/core/error.hpp"
#include "host/io/freesurfer.hpp"
#include "host/io/io_detail.hpp"
#include "host/io/surface_io.hpp"
#include "io_test_paths.hpp"

namespace cf {
namespace {

namespace fs = std::filesystem;

bool fs_have_nibabel() { return std::system("/usr/bin/python3 -c 'import nibabel.freesurfer' >/dev/null 2>&1") == 0; }

// Runs a Python script (written to `dir`/name) and returns its stdout+stderr; fails the test
// when it exits non-zero.
std::string fs_run_python(const fs::path& dir, const std::string& name, const std::string& code) {
  const fs::path script = dir / name, out = dir / (name + ".out");
  std::ofstream(script) << code;
  const std::string cmd = "/usr/bin/python3 -W error " + script.string() + " > " + out.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  const std::string text = io_detail::read_whole_file(out.string());
  EXPECT_EQ(status, 0) << text;
  return text;
}

template <class T>
void fs_write_raw(const fs::path& p, const std::vector<T>& v) {
  std::ofstream os(p, std::ios::binary);
  os.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}

std::uint32_t fs_bits(float x) {
  std::uint32_t u;
  std::memcpy(&u, &x, 4);
  return u;
}

// A test surface with float32-exact coordinates of both signs and magnitudes up to ~80 mm
// (a face list need not be a closed manifold for the reader).
struct FsCase {
  std::vector<float> coords;        // #V x 3
  std::vector<std::int32_t> faces;  // #F x 3
  std::vector<float> values;        // #V morph values
  int nv = 0, nf = 0;
};

FsCase fs_case() {
  FsCase c;
  c.nv = 57;
  c.nf = 101;
  for (int i = 0; i < c.nv; ++i) {
    for (int k = 0; k < 3; ++k) c.coords.push_back(static_cast<float>(80.0 * std::sin(0.37 * i + 1.3 * k) + 1e-3 * i));
    c.values.push_back(static_cast<float>(std::cos(0.21 * i) * 2.5 - 0.125));
  }
  for (int f = 0; f < c.nf; ++f)
    for (int k = 0; k < 3; ++k) c.faces.push_back((7 * f + 13 * k + k * k) % c.nv);
  return c;
}

SurfaceMesh fs_case_mesh(const FsCase& c) {
  SurfaceMesh s;
  s.V.resize(c.nv, 3);
  s.F.resize(c.nf, 3);
  for (int i = 0; i < c.nv; ++i)
    for (int k = 0; k < 3; ++k) s.V(i, k) = c.coords[static_cast<std::size_t>(3 * i + k)];
  for (int f = 0; f < c.nf; ++f)
    for (int k = 0; k < 3; ++k) s.F(f, k) = c.faces[static_cast<std::size_t>(3 * f + k)];
  return s;
}

void fs_expect_case(const FsCase& c, const SurfaceMesh& s) {
  ASSERT_EQ(s.num_vertices(), c.nv);
  ASSERT_EQ(s.num_faces(), c.nf);
  for (int i = 0; i < c.nv; ++i)
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(fs_bits(static_cast<float>(s.V(i, k))), fs_bits(c.coords[static_cast<std::size_t>(3 * i + k)]))
          << "vertex " << i;
  for (int f = 0; f < c.nf; ++f)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(s.F(f, k), c.faces[static_cast<std::size_t>(3 * f + k)]) << "face " << f;
}

FreeSurferVolumeGeometry fs_geometry() {
  FreeSurferVolumeGeometry g;
  g.head = {2, 0, 20};
  g.valid = "1  # volume info valid";
  g.filename = "/data/sub-01/mri/filled-pretess255.mgz";
  g.volume = {256, 256, 256};
  g.voxelsize = {1, 1, 1};
  g.xras = {-1, 0, 0};
  g.yras = {0, 0, -1};
  g.zras = {0, 1, 0};
  g.cras = {1.5, -22.25, 17.125};
  return g;
}

TEST(FreeSurfer, NibabelSurfaceAndMorphFilesReadBackExactly) {
  if (!fs_have_nibabel()) GTEST_SKIP() << "/usr/bin/python3 cannot import nibabel.freesurfer (Debian python3-nibabel)";
  const fs::path dir = test::scratch_dir("io_freesurfer_nibabel_in");
  const FsCase c = fs_case();
  fs_write_raw(dir / "coords.f32", c.coords);
  fs_write_raw(dir / "faces.i32", c.faces);
  fs_write_raw(dir / "values.f32", c.values);
  fs_run_python(dir, "write.py",
                "import numpy as np, nibabel.freesurfer as fs\n"
                "d='" +
                    dir.string() +
                    "/'\n"
                    "v=np.fromfile(d+'coords.f32','<f4').reshape(-1,3)\n"
                    "f=np.fromfile(d+'faces.i32','<i4').reshape(-1,3)\n"
                    "x=np.fromfile(d+'values.f32','<f4')\n"
                    "vi={'head':np.array([2,0,20]),'valid':'1  # volume info valid',"
                    "'filename':'/data/sub-01/mri/filled-pretess255.mgz','volume':np.array([256,256,256]),"
                    "'voxelsize':np.array([1.,1.,1.]),'xras':np.array([-1.,0,0]),'yras':np.array([0,0,-1.]),"
                    "'zras':np.array([0,1.,0]),'cras':np.array([1.5,-22.25,17.125])}\n"
                    "fs.write_geometry(d+'lh.pial',v,f,create_stamp='created by nibabel for cortexfold',"
                    "volume_info=vi)\n"
                    "fs.write_geometry(d+'rh.white',v,f)\n"
                    "fs.write_morph_data(d+'lh.thickness',x,fnum=len(f))\n"
                    "fs.write_morph_data(d+'lh.sulc',x)\n");
  const std::string pial = (dir / "lh.pial").string();
  EXPECT_EQ(detect_surface_format(pial), SurfaceFormat::FreeSurfer);
  EXPECT_EQ(freesurfer_file_kind(pial), FreeSurferFileKind::TriangleSurface);
  SurfaceMetadata meta;
  const SurfaceMesh s = read_surface(pial, &meta);
  fs_expect_case(c, s);
  EXPECT_EQ(meta.format, SurfaceFormat::FreeSurfer);
  EXPECT_EQ(meta.create_stamp, "created by nibabel for cortexfold");
  EXPECT_EQ(meta.structure_primary, "CortexLeft");
  EXPECT_EQ(meta.structure_secondary, "Pial");
  EXPECT_EQ(meta.geometric_type, "Anatomical");
  ASSERT_TRUE(meta.volume_geometry.has_value());
  const FreeSurferVolumeGeometry want = fs_geometry();
  const FreeSurferVolumeGeometry& g = *meta.volume_geometry;
  EXPECT_EQ(g.head, want.head);
  EXPECT_EQ(g.valid, want.valid);
  EXPECT_EQ(g.filename, want.filename);
  EXPECT_EQ(g.volume, want.volume);
  EXPECT_EQ(g.voxelsize, want.voxelsize);
  EXPECT_EQ(g.xras, want.xras);
  EXPECT_EQ(g.yras, want.yras);
  EXPECT_EQ(g.zras, want.zras);
  EXPECT_EQ(g.cras, want.cras);
  EXPECT_EQ(meta.ras_offset(), want.cras);

  SurfaceMetadata rmeta;
  fs_expect_case(c, read_surface((dir / "rh.white").string(), &rmeta));
  EXPECT_FALSE(rmeta.volume_geometry.has_value());
  EXPECT_EQ(rmeta.ras_offset(), (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(rmeta.structure_primary, "CortexRight");
  EXPECT_EQ(rmeta.structure_secondary, "GrayWhite");

  for (const char* m : {"lh.thickness", "lh.sulc"}) {
    SCOPED_TRACE(m);
    const std::string path = (dir / m).string();
    EXPECT_EQ(freesurfer_file_kind(path), FreeSurferFileKind::Morph);
    const FreeSurferMorph mo = read_freesurfer_morph(path);
    EXPECT_FALSE(mo.old_format);
    EXPECT_EQ(mo.faces, std::string(m) == "lh.thickness" ? c.nf : 0);
    const SurfaceTexture t = read_freesurfer_texture(path, s);
    EXPECT_EQ(t.name, std::string(m).substr(3));
    ASSERT_EQ(t.values.size(), c.values.size());
    for (std::size_t i = 0; i < c.values.size(); ++i)
      ASSERT_EQ(fs_bits(static_cast<float>(t.values[i])), fs_bits(c.values[i])) << i;
  }
}

TEST(FreeSurfer, OurSurfaceAndMorphFilesAreReadByNibabelEqual) {
  if (!fs_have_nibabel()) GTEST_SKIP() << "/usr/bin/python3 cannot import nibabel.freesurfer (Debian python3-nibabel)";
  const fs::path dir = test::scratch_dir("io_freesurfer_nibabel_out");
  const FsCase c = fs_case();
  fs_write_raw(dir / "coords.f32", c.coords);
  fs_write_raw(dir / "faces.i32", c.faces);
  fs_write_raw(dir / "values.f32", c.values);
  const FreeSurferVolumeGeometry g = fs_geometry();
  write_freesurfer_surface(fs_case_mesh(c), (dir / "lh.sphere").string(), &g, "created by cortexfold test");
  write_freesurfer_surface(fs_case_mesh(c), (dir / "lh.white").string());
  std::vector<double> vals(c.values.begin(), c.values.end());
  write_freesurfer_morph(vals, (dir / "lh.curv").string(), c.nf);
  // nibabel returns the coordinates widened to float64 and the morph values as big-endian
  // float32; both are compared bit by bit as float32. -W error: a warning (nibabel's "Unknown extension code" for a
  // malformed geometry head) fails the script.
  const std::string out = fs_run_python(
      dir, "read.py",
      "import numpy as np, nibabel.freesurfer as fs\n"
      "d='" +
          dir.string() +
          "/'\n"
          "v=np.fromfile(d+'coords.f32','<f4').reshape(-1,3)\n"
          "f=np.fromfile(d+'faces.i32','<i4').reshape(-1,3)\n"
          "x=np.fromfile(d+'values.f32','<f4')\n"
          "c,t,vi,st=fs.read_geometry(d+'lh.sphere',read_metadata=True,read_stamp=True)\n"
          "print('coords', np.array_equal(c.astype(np.float32),v), "
          "np.array_equal(c.astype(np.float32).view(np.uint32),v.view(np.uint32)))\n"
          "print('faces', np.array_equal(t,f))\n"
          "print('stamp', st)\n"
          "print('head', list(vi['head']))\n"
          "print('valid', vi['valid'])\n"
          "print('filename', vi['filename'])\n"
          "print('volume', list(vi['volume']))\n"
          "for k in ('voxelsize','xras','yras','zras','cras'): print(k, [float(a) for a in vi[k]])\n"
          "c2,t2=fs.read_geometry(d+'lh.white')\n"
          "print('plain', np.array_equal(c2.astype(np.float32),v), np.array_equal(t2,f))\n"
          "m=fs.read_morph_data(d+'lh.curv')\n"
          "print('morph', m.dtype.str, np.array_equal(m.astype('<f4').view(np.uint32), x.view(np.uint32)))\n");
  EXPECT_EQ(out,
            "coords True True\n"
            "faces True\n"
            "stamp created by cortexfold test\n"
            "head [2, 0, 20]\n"
            "valid 1  # volume info valid\n"
            "filename /data/sub-01/mri/filled-pretess255.mgz\n"
            "volume [256, 256, 256]\n"
            "voxelsize [1.0, 1.0, 1.0]\n"
            "xras [-1.0, 0.0, 0.0]\n"
            "yras [0.0, 0.0, -1.0]\n"
            "zras [0.0, 1.0, 0.0]\n"
            "cras [1.5, -22.25, 17.125]\n"
            "plain True True\n"
            "morph >f4 True\n");
}

TEST(FreeSurfer, OwnWriterRoundTripsAndCarriesTheFrame) {
  const fs::path dir = test::scratch_dir("io_freesurfer_own");
  const FsCase c = fs_case();
  FreeSurferVolumeGeometry g = fs_geometry();
  g.head = {20};
  g.cras = {0.1, -1e-7, 123.456789};  // 10 significant digits are kept
  const std::string p = (dir / "rh.sphere.reg").string();
  write_freesurfer_surface(fs_case_mesh(c), p, &g);
  SurfaceMetadata m;
  fs_expect_case(c, read_surface(p, &m));
  ASSERT_TRUE(m.volume_geometry.has_value());
  EXPECT_EQ(m.volume_geometry->head, std::vector<std::int32_t>{20});
  EXPECT_EQ(m.ras_offset(), g.cras);
  EXPECT_EQ(m.create_stamp, "created by cortexfold");
  EXPECT_EQ(m.structure_primary, "CortexRight");
  EXPECT_EQ(m.geometric_type, "Spherical");
  // "use real RAS" = 1: the coordinates are scanner RAS already, so no offset.
  g.head = {2, 1, 20};
  write_freesurfer_surface(fs_case_mesh(c), p, &g);
  read_surface(p, &m);
  EXPECT_EQ(m.volume_geometry->head, (std::vector<std::int32_t>{2, 1, 20}));
  EXPECT_EQ(m.ras_offset(), (std::array<double, 3>{0, 0, 0}));
  // Coordinates are stored as float32.
  SurfaceMesh s = fs_case_mesh(c);
  s.V(0, 0) = 1.0 / 3.0;
  write_freesurfer_surface(s, p);
  EXPECT_EQ(read_surface(p).V(0, 0), static_cast<double>(static_cast<float>(1.0 / 3.0)));
  // Bad arguments are usage errors.
  EXPECT_THROW(write_freesurfer_surface(s, p, nullptr, "two\nlines"), UsageError);
  g.head = {21};
  EXPECT_THROW(write_freesurfer_surface(s, p, &g), UsageError);
  EXPECT_THROW(write_freesurfer_morph({1.0, std::nan("")}, (dir / "lh.curv").string()), UsageError);
  EXPECT_THROW(write_freesurfer_morph({1e300}, (dir / "lh.curv").string()), UsageError);  // inf as float32
}

TEST(FreeSurfer, MorphFileOfAnotherSurfaceIsRefusedNamingBothFiles) {
  const fs::path dir = test::scratch_dir("io_freesurfer_mismatch");
  const FsCase c = fs_case();
  const std::string surf = (dir / "lh.white").string(), morph = (dir / "lh.thickness").string();
  write_freesurfer_surface(fs_case_mesh(c), surf);
  write_freesurfer_morph(std::vector<double>(static_cast<std::size_t>(c.nv + 3), 2.0), morph);
  const SurfaceMesh s = read_surface(surf);
  try {
    (void)read_freesurfer_texture(morph, s);
    FAIL() << "accepted a morph file with 60 values for 57 vertices";
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), "count-mismatch");
    EXPECT_EQ(e.exit_code(), 1);
    EXPECT_EQ(std::string(e.what()), morph + ": holds 60 values but the surface " + surf +
                                         " has 57 vertices; the morph file belongs to another surface (another "
                                         "subject or hemisphere?)");
  }
}

TEST(FreeSurfer, OldFormatMorphFileIsReadAsHundredths) {
  const fs::path dir = test::scratch_dir("io_freesurfer_old");
  // 3 vertices, 1 face, int16 big-endian 123, -45, 0.
  const std::string bytes("\x00\x00\x03\x00\x00\x01\x00\x7b\xff\xd3\x00\x00", 12);
  const std::string p = (dir / "lh.curv").string();
  std::ofstream(p, std::ios::binary) << bytes;
  EXPECT_EQ(freesurfer_file_kind(p), FreeSurferFileKind::OldMorph);
  const FreeSurferMorph m = read_freesurfer_morph(p);
  EXPECT_TRUE(m.old_format);
  EXPECT_EQ(m.faces, 1);
  EXPECT_EQ(m.values, (std::vector<double>{1.23, -0.45, 0.0}));
}

TEST(FreeSurfer, DetectedByMagicNumberWhateverTheName) {
  const fs::path dir = test::scratch_dir("io_freesurfer_detect");
  const FsCase c = fs_case();
  for (const char* name : {"lh.white.preaparc", "surface", "brain.off", "pial.gii"}) {
    SCOPED_TRACE(name);
    const std::string p = (dir / name).string();
    write_freesurfer_surface(fs_case_mesh(c), p);
    EXPECT_EQ(detect_surface_format(p), SurfaceFormat::FreeSurfer);
    fs_expect_case(c, read_surface(p));
  }
  // Binary STL headers are free text: .stl stays STL.
  write_freesurfer_surface(fs_case_mesh(c), (dir / "x.stl").string());
  EXPECT_EQ(detect_surface_format((dir / "x.stl").string()), SurfaceFormat::Stl);
  // A path that does not exist is judged by its name.
  EXPECT_EQ(detect_surface_format((dir / "absent.off").string()), SurfaceFormat::Off);
  try {
    (void)detect_surface_format((dir / "lh.absent").string());
    FAIL() << "a name without a known extension and no file was accepted";
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), "unsupported");
    EXPECT_NE(std::string(e.what()).find("FreeSurfer surface magic number 0xFFFFFE"), std::string::npos) << e.what();
  }
  // Quadrangle surfaces (0xFFFFFD) are recognised and refused; a morph file is not a surface.
  const std::string q = (dir / "lh.quad").string();
  std::ofstream(q, std::ios::binary) << std::string("\xff\xff\xfd\x00\x00\x04\x00\x00\x01", 9);
  EXPECT_EQ(freesurfer_file_kind(q), FreeSurferFileKind::QuadSurface);
  EXPECT_EQ(detect_surface_format(q), SurfaceFormat::FreeSurfer);
  const std::string m = (dir / "lh.curv").string();
  write_freesurfer_morph({0.5, 1.5}, m);
  EXPECT_EQ(freesurfer_file_kind(m), FreeSurferFileKind::Morph);
  for (const std::string& p : {q, m}) {
    try {
      (void)read_surface(p);
      FAIL() << p << " was read as a surface";
    } catch (const DataError& e) {
      EXPECT_EQ(e.kind(), "unsupported");
      EXPECT_NE(std::string(e.what()).find(p == q ? "quadrangle surface" : "morph (curv) file"), std::string::npos)
          << e.what();
    }
  }
}

TEST(FreeSurfer, NameSaysStructureAndGeometricType) {
  auto meta = [](const char* name) {
    SurfaceMetadata m;
    freesurfer_name_metadata(name, m);
    return m.structure_primary + "|" + m.structure_secondary + "|" + m.geometric_type;
  };
  EXPECT_EQ(meta("/subj/surf/lh.pial"), "CortexLeft|Pial|Anatomical");
  EXPECT_EQ(meta("rh.white"), "CortexRight|GrayWhite|Anatomical");
  EXPECT_EQ(meta("lh.sphere.reg"), "CortexLeft||Spherical");
  EXPECT_EQ(meta("rh.inflated"), "CortexRight||Inflated");
  EXPECT_EQ(meta("lh.very_inflated"), "CortexLeft||VeryInflated");
  EXPECT_EQ(meta("lh.graymid"), "CortexLeft|MidThickness|Anatomical");
  EXPECT_EQ(meta("brain.surf"), "||Anatomical");
}

}  // namespace
}  // namespace cf
