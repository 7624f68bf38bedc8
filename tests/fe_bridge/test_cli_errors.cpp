// The command line's contract for bad input: exit code 1, one line `error: …` on stderr (the
// last; progress lines may precede it) naming the thing and the value, and no output file
// left behind.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "fe_bridge/api/errors.hpp"
#include "fe_bridge/solver/grid.hpp"
#include "io/write_h5.hpp"
#include "mesher/core/metric.hpp"
#include "tests/fe_bridge/cli_util.hpp"

namespace aniquad::test {
namespace {

/// Checks the error contract; `names` are substrings the message must contain.
void expect_bad_input(const std::string& args, const std::vector<std::string>& names,
                      const std::vector<std::string>& inputs = {},
                      const std::filesystem::path& given_dir = {}) {
  SCOPED_TRACE("aniquad " + args);
  const auto dir = given_dir.empty() ? test_dir() : given_dir;
  std::vector<std::string> words;
  std::istringstream in(args);
  for (std::string w; in >> w;) words.push_back(w);
  const CliResult r = run_in_process(words, dir);
  EXPECT_EQ(r.rc, 1) << r.err;
  ASSERT_FALSE(r.err.empty());
  // Progress lines may come first (stderr); the error is the one last line `error: …`.
  std::vector<std::string> lines;
  std::istringstream err(r.err);
  for (std::string l; std::getline(err, l);) lines.push_back(l);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back().rfind("error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count_if(lines.begin(), lines.end(),
                          [](const std::string& l) { return l.rfind("error: ", 0) == 0; }),
            1)
      << r.err;
  EXPECT_EQ(r.err.back(), '\n');
  for (const std::string& n : names)
    EXPECT_NE(lines.back().find(n), std::string::npos) << "'" << n << "' not in: " << lines.back();
  EXPECT_EQ(outputs_in(dir, inputs), std::vector<std::string>{});
}

TEST(CliHelp, HelpAndVersionExitZero) {
  const auto dir = test_dir();
  for (const std::string args : {"--help", "--version", "mesh --help", "convert --help", "adapt --help",
                                 "quality --help", "bench --help"}) {
    SCOPED_TRACE(args);
    std::vector<std::string> words;
    std::istringstream in(args);
    for (std::string w; in >> w;) words.push_back(w);
    const CliResult r = run_in_process(words, dir);
    EXPECT_EQ(r.rc, 0) << r.err;
    EXPECT_FALSE(r.out.empty());
  }
  EXPECT_NE(run_in_process({"--version"}, dir).out.find("aniquad 0."), std::string::npos);
  EXPECT_NE(run_in_process({"mesh", "--help"}, dir).out.find("--case"), std::string::npos);
  // The installed binary agrees (one subprocess, for the exit code of main itself).
  const CliResult exe = run_aniquad("--version", dir);
  EXPECT_EQ(exe.rc, 0);
  EXPECT_NE(exe.out.find("aniquad 0."), std::string::npos);
}

TEST(CliErrors, UnknownCase) {
  expect_bad_input("mesh --case teapot -o x.h5", {"teapot"});
}

TEST(CliErrors, UnknownParam) {
  expect_bad_input("mesh --case plate --param wobble=2 -o x.h5", {"wobble"});
}

TEST(CliErrors, ParamWithoutEquals) {
  expect_bad_input("mesh --case plate --param scale -o x.h5", {"scale"});
}

TEST(CliErrors, ParamNotANumber) {
  expect_bad_input("mesh --case plate --param scale=abc -o x.h5", {"abc"});
}

TEST(CliErrors, MissingGeometryFile) {
  expect_bad_input("mesh nowhere.step --metric-iso 0.1 -o x.h5", {"nowhere.step"});
}

TEST(CliErrors, GeometryFileThatIsNotCad) {
  const auto dir = test_dir();
  std::ofstream(dir / "notes.step") << "this is not a STEP file\n";
  expect_bad_input("mesh notes.step --metric-iso 0.1 -o x.h5", {"notes.step"}, {"notes.step"}, dir);
}

TEST(CliErrors, NonSpdConstantMetric) {
  expect_bad_input("mesh --case plate --metric-const 100,-4,1,0,0,0 -o x.h5", {"-4"});
}

TEST(CliErrors, NanFieldInPriorSolution) {
  const auto dir = test_dir();
  const OutputMesh m = grid_with_field(8, [](double x, double y) { return x + y; });
  // io::write_h5 refuses NaN itself, so the NaN is put in afterwards with h5py, as another
  // program's file would have it.
  io::write_h5(m, (dir / "prior.h5").string());
  const CliResult py = run_shell(
      "/usr/bin/python3 -c \"import h5py; f = h5py.File('prior.h5', 'r+'); "
      "f['/Fields/u'][17] = float('nan'); f.close()\"",
      dir);
  ASSERT_EQ(py.rc, 0) << py.err;
  expect_bad_input("adapt prior.h5 --field u --complexity 100 -o next.h5", {"prior.h5"},
                   {"prior.h5", "prior.xdmf", "prior.mesh.xdmf"}, dir);
}

TEST(CliErrors, FieldThatDoesNotExist) {
  const auto dir = test_dir();
  io::write_h5(grid_with_field(8, [](double x, double y) { return x * y; }), (dir / "prior.h5").string());
  expect_bad_input("adapt prior.h5 --field pressure --complexity 100 -o next.h5", {"pressure"},
                   {"prior.h5", "prior.xdmf", "prior.mesh.xdmf"}, dir);
}

TEST(CliErrors, ConvertOddBoundary) {
  const auto dir = test_dir();
  io::write_h5(odd_boundary_triangles(), (dir / "tri.h5").string());
  expect_bad_input("convert tri.h5 --metric-iso 0.2 -o quads.h5", {"9"},
                   {"tri.h5", "tri.xdmf", "tri.mesh.xdmf"}, dir);
}

// A BREP file OpenCASCADE fails on as it is and with its faces sewn (the first 2000 bytes of
// OCC's Axis_of_bearing.brep: "gp_Trsf::SetValues, null determinant") is a one-line error
// naming the file, OpenCASCADE and both tries, and leaves no output. (Axis_of_bearing.brep
// itself, once an OpenCASCADE exception Gmsh 4.8 let through its API, is read sewn:
// CliMesh.OccSampleBrepsAllQuads; the conversion of such exceptions: GmshGuarded.*.)
TEST(CliErrors, OpenCascadeFailsInTheReaderEitherWay) {
  const std::string f = "/usr/share/opencascade/data/occ/Axis_of_bearing.brep";
  ASSERT_TRUE(std::filesystem::exists(f)) << f << " (package occt-misc)";
  const auto dir = test_dir();
  std::ifstream in(f, std::ios::binary);
  std::string head(2000, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  std::ofstream(dir / "cut.brep", std::ios::binary) << head;
  expect_bad_input("mesh cut.brep --metric-iso 5 -o out.h5",
                   {"cut.brep: reading: ", "OpenCASCADE", "; also with OpenCASCADE's sewing and repair"},
                   {"cut.brep"}, dir);
}

// A metric failure inside a patch's work (metric:: knows no patch) names the patch; other
// errors, which name their entity themselves, pass unchanged; a result passes through.
TEST(CliErrors, MetricFailureNamesThePatch) {
  try {
    (void)on_patch(42, [] { return metric::log(Mat2{{1.0, 2.0}, {2.0, 1.0}}); });
    FAIL() << "no throw";
  } catch (const std::domain_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("patch 42: metric::log: matrix is not SPD", 0), 0u) << e.what();
  }
  try {
    on_patch(42, [] { throw std::runtime_error("curve 3: broken"); });
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "curve 3: broken");
  }
  EXPECT_EQ(on_patch(42, [] { return 7; }), 7);
}

}  // namespace
}  // namespace aniquad::test

namespace aniquad::test {
namespace {

TEST(CliErrors, OrderIsOneOrTwoAndForQuads) {
  expect_bad_input("mesh --case plate --order 3 -o x.h5", {"--order", "3"});
  expect_bad_input("mesh --case plate --order 2 --stage background -o x.h5", {"--order 2", "background"});
  expect_bad_input("adapt prior.xdmf --field u --order 0 -o x.h5", {"--order", "0"});
}

// NaN and infinities are refused by name for every numeric option (CLI11 reads them as numbers:
// --metric-iso nan used to be ignored, the case's own metric taken); an empty output name too.
TEST(CliErrors, NonFiniteNumbersAndEmptyOutputAreRefused) {
  expect_bad_input("mesh --case plate --metric-iso nan -o x.h5", {"--metric-iso", "nan"});
  expect_bad_input("mesh --case plate --metric-const 1,1,nan,0,0,0 -o x.h5", {"--metric-const", "nan"});
  expect_bad_input("mesh --case plate --hausd inf -o x.h5", {"--hausd", "inf"});
  expect_bad_input("mesh --case plate --hmax nan -o x.h5", {"--hmax"});
  expect_bad_input("mesh --case plate --gradation -inf -o x.h5", {"--gradation"});
  expect_bad_input("mesh --case plate --param s=nan -o x.h5", {"--param", "s=nan"});
  expect_bad_input("adapt prior.xdmf --field u --complexity nan -o x.h5", {"--complexity"});
  const auto dir = test_dir();
  const CliResult r = run_in_process({"mesh", "--case", "plate", "-o", ""}, dir);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("-o/--output: the file name is empty"), std::string::npos) << r.err;
}

// A .geo file is a program: its commands that reach the system are refused unless trusted,
// in the file and in what it Includes; comments do not count.
TEST(CliErrors, GeoCommandsThatReachTheSystemAreRefused) {
  const auto dir = test_dir();
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const std::string flag = (dir / "ran").string();
  const std::string evil = write("evil.geo", "SetFactory(\"OpenCASCADE\");\nSystemCall \"touch " + flag +
                                                 "\";\nSphere(1) = {0,0,0,1};\n");
  const std::string ends = write(
      "ends.geo", "SetFactory(\"OpenCASCADE\");\n// Exit; (a comment)\nSphere(1) = {0,0,0,1};\nExit;\n");
  const std::string inc = write("inc.geo", "Include \"evil.geo\";\n");
  expect_bad_input("mesh " + evil + " --metric-iso 0.3 -o x.h5", {"evil.geo:2", "SystemCall", "--trust-geo"},
                   {"evil.geo", "ends.geo", "inc.geo"}, dir);
  expect_bad_input("mesh " + ends + " --metric-iso 0.3 -o x.h5", {"ends.geo:4", "Exit"},
                   {"evil.geo", "ends.geo", "inc.geo"}, dir);
  expect_bad_input("mesh " + inc + " --metric-iso 0.3 -o x.h5", {"evil.geo:2", "SystemCall"},
                   {"evil.geo", "ends.geo", "inc.geo"}, dir);
  expect_bad_input("quality x.h5 --geometry " + evil, {"SystemCall"}, {"evil.geo", "ends.geo", "inc.geo"},
                   dir);
  EXPECT_FALSE(std::filesystem::exists(flag)) << "the command ran";
  // Trusted, it runs (as Gmsh would).
  const CliResult r = run_aniquad("-q mesh " + evil + " --metric-iso 0.3 --trust-geo -o t.h5", dir);
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(flag));
}

// The output is checked before any work: its extension decides the format (.h5 + .xdmf, or
// .msh) and anything else is refused; an output that is an input, or a target that exists and
// is not a regular file (a directory, a FIFO), is refused and left as it was.
TEST(CliErrors, OutputTargetsThatCannotBeWrittenAreRefused) {
  const auto dir = test_dir();
  expect_bad_input("mesh --case plate -o x.vtk", {"x.vtk", "'.vtk'", ".h5 or .msh"}, {}, dir);
  expect_bad_input("mesh --case plate -o x", {"unsupported output format"}, {}, dir);
  ASSERT_EQ(run_aniquad("-q mesh --case plate --stage background -o tri.msh", dir).rc, 0);
  const std::string before = slurp(dir / "tri.msh");
  expect_bad_input("convert " + (dir / "tri.msh").string() + " --case plate -o " + (dir / "tri.msh").string(),
                   {"tri.msh", "overwrite the input"}, {"tri.msh", "tri.quality.json"}, dir);
  EXPECT_EQ(slurp(dir / "tri.msh"), before) << "the input was changed";
  std::filesystem::create_directories(dir / "d.xdmf");
  expect_bad_input("mesh --case plate -o " + (dir / "d.h5").string(), {"d.xdmf", "not a regular file"},
                   {"tri.msh", "tri.quality.json", "d.xdmf"}, dir);
  EXPECT_TRUE(std::filesystem::is_directory(dir / "d.xdmf"));
  ASSERT_EQ(::mkfifo((dir / "f.h5").c_str(), 0600), 0);
  expect_bad_input("mesh --case plate -o " + (dir / "f.h5").string(), {"f.h5", "not a regular file"},
                   {"tri.msh", "tri.quality.json", "d.xdmf", "f.h5"}, dir);
  EXPECT_TRUE(std::filesystem::is_fifo(dir / "f.h5"));
  // convert writes the format its name says (it wrote HDF5 into x.msh).
  const CliResult r = run_aniquad("-q convert tri.msh --case plate -o q.msh", dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(slurp(dir / "q.msh").rfind("$MeshFormat", 0), 0u);
  EXPECT_FALSE(std::filesystem::exists(dir / "q.xdmf"));
}

// A job larger than the machine is refused from an estimate of the metric, before anything is
// allocated (it grew to 8 GiB before): a named estimate and the option to change.
TEST(CliErrors, HugeJobsAreRefusedBeforeTheyAllocate) {
  expect_bad_input("mesh --case plate --metric-iso 1e-9 -o x.h5", {"1e+18 quads", "--max-quads"});
  expect_bad_input("mesh --case plate --metric-const 1e12,1e12,1e12,0,0,0 -o x.h5", {"quads", "--max-quads"});
  expect_bad_input("mesh --case cylinder --param c=1e-6 -o x.h5", {"quads", "--max-quads"});
  expect_bad_input("mesh --case plate --max-quads 100 -o x.h5", {"756 quads", "--max-quads 100"});
  const auto dir = test_dir();
  std::ofstream(dir / "s.geo") << "SetFactory(\"OpenCASCADE\");\nSphere(1) = {0, 0, 0, 1};\n";
  expect_bad_input("mesh " + (dir / "s.geo").string() + " --hausd 1e-9 -o x.h5",
                   {"--hausd 1e-09", "--max-quads"}, {"s.geo"}, dir);
  EXPECT_EQ(run_aniquad("-q mesh --case plate --max-quads 1000 -o ok.h5", dir).rc, 0);
}

// Memory that runs out all the same (a limit below the estimate's machine): one clear line,
// exit 1, nothing written (it was a bare "error: std::bad_alloc").
TEST(CliErrors, OutOfMemoryIsOneClearLine) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space: ulimit -v cannot apply";
#endif
  const auto dir = test_dir();
  const CliResult r = run_shell("sh -c 'ulimit -v 800000; exec " + std::string(ANIQUAD_EXE) +
                                    " -q mesh --case plate --metric-iso 0.0006 --max-quads 1e9 -o big.h5'",
                                dir);
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("error: out of memory"), std::string::npos) << r.err;
  EXPECT_EQ(outputs_in(dir), std::vector<std::string>{});
}

}  // namespace
}  // namespace aniquad::test
