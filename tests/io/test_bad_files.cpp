// Every kind of bad input gives one IoError naming the file, the dataset and the problem;
// a failed write never damages an existing file and leaves no .tmp behind.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "io/io_error.hpp"
#include "io/read_mesh.hpp"
#include "io/write_h5.hpp"
#include "tests/io/io_fixtures.hpp"

namespace aniquad::io {
namespace {
using test::TempDir;

::testing::AssertionResult contains(const std::string& s, const std::string& sub) {
  if (s.find(sub) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << s << "' does not contain '" << sub << "'";
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  }
  return "(no IoError thrown)";
}

// Writes the sample mesh to dir/name and runs `edit` (h5py code on the open file `f`).
std::string edited_file(const TempDir& dir, const std::string& name, const std::string& edit) {
  write_h5(test::sample_mesh(), dir.file(name));
  std::string out;
  const int rc = test::run_python(
      dir, "import h5py, numpy as np\nf = h5py.File('" + name + "', 'r+')\n" + edit + "\nf.close()\n", out);
  EXPECT_EQ(rc, 0) << out;
  return dir.file(name);
}

TEST(IoBadFiles, MissingFile) {
  TempDir dir("missing");
  const std::string p = dir.file("nope.h5");
  EXPECT_EQ(error_of([&] { (void)read_h5_mesh(p); }), p + ": no such file");
  EXPECT_TRUE(
      contains(error_of([&] { (void)read_solution(dir.file("nope.xdmf")); }), "nope.xdmf: no such file"));
}

TEST(IoBadFiles, NotHdf5) {
  TempDir dir("nothdf");
  test::write_bytes(dir.file("text.h5"), "this is not an HDF5 file\n");
  EXPECT_EQ(error_of([&] { (void)read_h5_mesh(dir.file("text.h5")); }),
            dir.file("text.h5") + ": not an HDF5 file");
}

TEST(IoBadFiles, TruncatedToHalf) {
  TempDir dir("trunc");
  write_h5(test::sample_mesh(8, 8), dir.file("t.h5"));
  const std::string bytes = test::read_bytes(dir.file("t.h5"));
  test::write_bytes(dir.file("t.h5"), bytes.substr(0, bytes.size() / 2));
  const std::string e = error_of([&] { (void)read_h5_mesh(dir.file("t.h5")); });
  EXPECT_TRUE(contains(e, dir.file("t.h5") + ": cannot open (truncated or corrupt HDF5 file)"));
  EXPECT_TRUE(contains(error_of([&] { (void)read_solution(dir.file("t.xdmf")); }), "truncated or corrupt"));
}

TEST(IoBadFiles, MissingDataset) {
  TempDir dir("nods");
  const std::string p = edited_file(dir, "m.h5", "del f['/Mesh/patch']");
  EXPECT_EQ(error_of([&] { (void)read_h5_mesh(p); }), p + ": /Mesh/patch: missing dataset");
  EXPECT_EQ(error_of([&] { (void)read_solution(dir.file("m.xdmf")); }), p + ": /Mesh/patch: missing dataset");
}

TEST(IoBadFiles, WrongShape) {
  TempDir dir("shape");
  const std::string p = edited_file(dir, "s.h5",
                                    "g = f['/Mesh/geometry'][:, :2]\ndel f['/Mesh/geometry']\n"
                                    "f['/Mesh/geometry'] = g");
  EXPECT_EQ(error_of([&] { (void)read_h5_mesh(p); }), p + ": /Mesh/geometry: shape 20x2, expected *x3");
  // The XDMF still declares 20x3.
  EXPECT_EQ(error_of([&] { (void)read_solution(dir.file("s.xdmf")); }),
            p + ": /Mesh/geometry: shape 20x2, but " + dir.file("s.xdmf") + " declares Dimensions 20 3");
}

TEST(IoBadFiles, NanValue) {
  TempDir dir("nan");
  const std::string p = edited_file(dir, "n.h5", "f['/Fields/u'][3] = np.nan");
  EXPECT_EQ(error_of([&] { (void)read_h5_mesh(p); }),
            p + ": /Fields/u: non-finite value nan at flat index 3");
  EXPECT_EQ(error_of([&] { (void)read_solution(dir.file("n.xdmf")); }),
            p + ": /Fields/u: non-finite value nan at flat index 3");
}

TEST(IoBadFiles, FieldSizeMismatch) {
  TempDir dir("fsize");
  const std::string p =
      edited_file(dir, "f.h5", "u = f['/Fields/u'][:-1]\ndel f['/Fields/u']\nf['/Fields/u'] = u");
  EXPECT_EQ(error_of([&] { (void)read_h5_mesh(p); }),
            p + ": /Fields/u: field 'u' has 19 values, mesh has 20 nodes");
}

TEST(IoBadFiles, NodeIdOutOfRange) {
  TempDir dir("ids");
  const std::string p = edited_file(dir, "i.h5", "f['/Mesh/topology'][2, 1] = 99");
  EXPECT_EQ(error_of([&] { (void)read_h5_mesh(p); }),
            p + ": /Mesh/topology: row 2 references node 99, mesh has 20 nodes");
  EXPECT_EQ(error_of([&] { (void)read_solution(dir.file("i.xdmf")); }),
            dir.file("i.xdmf") + ": Topology: entry 9 is node 99, mesh has 20 nodes");
}

TEST(IoBadFiles, XdmfNotXml) {
  TempDir dir("xml");
  test::write_bytes(dir.file("b.xdmf"), "<Xdmf><Domain><Grid></Domain>");
  EXPECT_TRUE(contains(error_of([&] { (void)read_solution(dir.file("b.xdmf")); }),
                       dir.file("b.xdmf") + ": not valid XML ("));
}

TEST(IoBadFiles, XdmfWithoutMesh) {
  TempDir dir("nogrid");
  test::write_bytes(dir.file("e.xdmf"), "<Xdmf Version=\"3.0\"><Domain></Domain></Xdmf>");
  EXPECT_EQ(error_of([&] { (void)read_solution(dir.file("e.xdmf")); }),
            dir.file("e.xdmf") + ": no Grid with a Topology and a Geometry");
}

TEST(IoBadFiles, WriteRejectsInvalidNodeIdAndCreatesNothing) {
  TempDir dir("wids");
  OutputMesh m = test::sample_mesh();
  m.quads[3][2] = 99;
  EXPECT_EQ(error_of([&] { write_h5(m, dir.file("w.h5")); }),
            dir.file("w.h5") + ": /Mesh/topology: quad 3 references node 99, mesh has 20 nodes");
  EXPECT_TRUE(std::filesystem::is_empty(dir.path));
}

TEST(IoBadFiles, WriteRejectsWrongSizes) {
  TempDir dir("wsize");
  OutputMesh m = test::sample_mesh();
  m.node_fields[1].values.pop_back();
  EXPECT_EQ(error_of([&] { write_h5(m, dir.file("w.h5")); }),
            dir.file("w.h5") + ": /Fields/vel: field 'vel' has 59 values, mesh has 20 nodes x 3 components");
  m = test::sample_mesh();
  m.quad_quality[2] = std::nan("");
  EXPECT_EQ(error_of([&] { write_h5(m, dir.file("w.h5")); }),
            dir.file("w.h5") + ": /Mesh/quality: non-finite value nan in row 2");
  m = test::sample_mesh();
  m.node_fields[0].name = "a/b";
  EXPECT_EQ(error_of([&] { write_h5(m, dir.file("w.h5")); }),
            dir.file("w.h5") + ": /Fields: invalid or repeated field name 'a/b'");
  EXPECT_TRUE(std::filesystem::is_empty(dir.path));
}

TEST(IoBadFiles, WriteIntoMissingDirectoryNamesTheFile) {
  TempDir dir("wdir");
  const std::string p = dir.file("no/such/dir/x.h5");
  EXPECT_TRUE(
      contains(error_of([&] { write_h5(test::sample_mesh(), p); }), p + ": cannot create " + p + ".tmp"));
}

TEST(IoBadFiles, FailureHalfWayLeavesOldFileByteIdentical) {
  TempDir dir("partial");
  write_h5(test::sample_mesh(2, 2), dir.file("p.h5"));
  const std::string old_h5 = test::read_bytes(dir.file("p.h5"));
  const std::string old_xdmf = test::read_bytes(dir.file("p.xdmf"));
  for (const std::string stop : {"/Mesh/geometry", "/Mesh/metric", "/Boundary/curve", "/Fields/vel"}) {
    SCOPED_TRACE(stop);
    WriteOptions o;
    std::vector<std::string> seen;
    o.after_dataset = [&](const std::string& ds) {
      seen.push_back(ds);
      if (ds == stop) throw std::runtime_error("injected failure");
    };
    EXPECT_EQ(error_of([&] { write_h5(test::sample_mesh(6, 5), dir.file("p.h5"), o); }),
              dir.file("p.h5") + ": " + stop + ": injected failure");
    EXPECT_EQ(seen.back(), stop);
    EXPECT_EQ(test::read_bytes(dir.file("p.h5")), old_h5);
    EXPECT_EQ(test::read_bytes(dir.file("p.xdmf")), old_xdmf);
    EXPECT_FALSE(test::has_tmp_files(dir));
    EXPECT_EQ(read_h5_mesh(dir.file("p.h5")).quads.size(), 4u);
  }
}

}  // namespace
}  // namespace aniquad::io
