// The bad-input corpus: every case runs the command line on a copy of one folder holding valid
// inputs, broken inputs and the outputs of earlier runs (x.h5 + x.xdmf + report + pictures,
// m.msh + report). Each must exit with its code, print one line `error: …` (the last on
// stderr) naming the thing and the value, and leave every file in the folder byte-identical,
// with nothing added (no partial output, no temporary, no stage folder).
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "fe_bridge/solver/grid.hpp"
#include "io/read_mesh.hpp"
#include "io/write_h5.hpp"
#include "tests/fe_bridge/cli_util.hpp"

namespace aniquad::test {
namespace {
namespace fs = std::filesystem;

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

/// The shared folder: valid inputs, broken ones, and earlier outputs to keep intact.
fs::path make_base(const fs::path& dir) {
  auto ok = [&](const std::string& args) {
    const CliResult r = run_aniquad("-q " + args, dir);
    ASSERT_EQ(r.rc, 0) << args << "\n" << r.err;
  };
  ok("mesh --case plate --stage background -o plate_tri.msh");
  ok("mesh --case plate --stage background -o tri.h5");
  ok("mesh --case plate --stage background -o m.msh");  // an earlier .msh output (+ report)
  ok("mesh --case plate --picture -o x.h5");            // an earlier .h5 output (+ report, pictures)
  for (const char* f : {"plate_tri.quality.json", "tri.quality.json"}) fs::remove(dir / f);
  const OutputMesh prior = grid_with_field(8, [](double x, double y) { return x * y; });
  io::write_h5(prior, (dir / "prior.h5").string());
  // A prior whose field has a NaN, as another program would write it (h5py).
  io::write_h5(prior, (dir / "prior_nan.h5").string());
  const CliResult py = run_shell(
      "/usr/bin/python3 -c \"import h5py; f = h5py.File('prior_nan.h5', 'r+'); f['/Fields/u'][17] = "
      "float('nan'); f.close()\"",
      dir);
  EXPECT_EQ(py.rc, 0) << py.err;
  fs::remove(dir / "prior_nan.xdmf");
  io::write_h5(odd_boundary_triangles(), (dir / "odd.h5").string());  // 9 boundary edges
  fs::remove(dir / "odd.xdmf");
  // The plate's triangles stored twice, on top of each other (nodes repeated).
  {
    OutputMesh t = io::read_h5_mesh((dir / "tri.h5").string());
    OutputMesh twice;
    twice.nodes = t.nodes;
    twice.nodes.insert(twice.nodes.end(), t.nodes.begin(), t.nodes.end());
    const auto n = static_cast<std::int64_t>(t.nodes.size());
    for (int copy = 0; copy < 2; ++copy)
      for (std::size_t i = 0; i < t.triangles.size(); ++i) {
        twice.triangles.push_back(
            {t.triangles[i][0] + copy * n, t.triangles[i][1] + copy * n, t.triangles[i][2] + copy * n});
        twice.triangle_patch.push_back(t.triangle_patch[i]);
      }
    io::write_h5(twice, (dir / "twice.h5").string());
    fs::remove(dir / "twice.xdmf");
  }
  const std::string msh = slurp(dir / "plate_tri.msh");
  {  // a node's x replaced by nan: the first node line of the surface block ("2 1 0 N")
    std::istringstream in(msh);
    std::string line, out;
    bool nodes = false, in_surface = false;
    int skip = 0;
    bool done = false;
    while (std::getline(in, line)) {
      if (line == "$Nodes") nodes = true;
      if (nodes && !done) {
        std::istringstream h(line);
        int dim = -1, tag = 0, param = 0;
        long count = 0;
        if (!in_surface && (h >> dim >> tag >> param >> count) && dim == 2 && count > 0) {
          in_surface = true;
          skip = static_cast<int>(count);  // the tags come first, then the coordinates
        } else if (in_surface && skip > 0) {
          --skip;
        } else if (in_surface && skip == 0) {
          line = "nan" + line.substr(line.find(' '));
          done = true;
        }
      }
      out += line + "\n";
    }
    write_text(dir / "nan.msh", out);
  }
  {  // a $Nodes header that declares 1e12 nodes
    std::istringstream in(msh);
    std::string line, out;
    bool next = false;
    while (std::getline(in, line)) {
      if (next) {
        std::istringstream h(line);
        long blocks = 0, count = 0, lo = 0, hi = 0;
        h >> blocks >> count >> lo >> hi;
        line = std::to_string(blocks) + " 1000000000000 " + std::to_string(lo) + " 1000000000000";
        next = false;
      }
      if (line == "$Nodes") next = true;
      out += line + "\n";
    }
    write_text(dir / "huge.msh", out);
  }
  write_text(dir / "text.h5", "this is not an HDF5 file\n");
  write_text(dir / "trunc.h5", slurp(dir / "prior.h5").substr(0, 3000));
  write_text(dir / "bad.xdmf", "<Xdmf><Domain><Grid>\n");
  write_text(dir / "g.igs", "garbage\n");
  write_text(dir / "g.brep", "garbage\n");
  write_text(dir / "g.step", "ISO-10303-21;\ngarbage\n");
  write_text(dir / "model.stl", "solid x\nendsolid x\n");
  write_text(dir / "points.geo", "Point(1) = {0,0,0}; Point(2) = {1,0,0}; Line(1) = {1,2};\n");
  write_text(dir / "evil.geo",
             "SetFactory(\"OpenCASCADE\");\nSystemCall \"touch ran\";\nSphere(1) = {0,0,0,1};\n");
  write_text(dir / "exit.geo", "SetFactory(\"OpenCASCADE\");\nSphere(1) = {0,0,0,1};\nExit;\n");
  write_text(dir / "sphere.geo", "SetFactory(\"OpenCASCADE\");\nSphere(1) = {0,0,0,1};\n");
  fs::create_directories(dir / "folder.step");
  return dir;
}

struct BadCase {
  std::string args;                                 ///< aniquad's arguments (shell words, no quoting)
  std::vector<std::string> words;                   ///< the error line must contain each
  int rc = 1;                                       ///< expected exit code
  std::function<void(const fs::path&)> setup = {};  ///< extra set-up in the case's folder
  double file_size_limit = 0.0;                     ///< RLIMIT_FSIZE for the run (0: none)
};

/// Runs one case in process on a copy of `base`; returns "" or what went wrong.
void run_case(const BadCase& c, const fs::path& base, const fs::path& dir) {
  SCOPED_TRACE("aniquad " + c.args);
  fs::remove_all(dir);
  fs::copy(base, dir, fs::copy_options::recursive);
  if (c.setup) c.setup(dir);
  const auto before = files_in(dir, true);
  std::vector<std::string> words{"-q"};
  std::istringstream in(c.args);
  for (std::string w; in >> w;) words.push_back(w == "''" ? std::string() : w);
  rlimit old{};
  if (c.file_size_limit > 0) {
    getrlimit(RLIMIT_FSIZE, &old);
    rlimit lim = old;
    lim.rlim_cur = static_cast<rlim_t>(c.file_size_limit);
    setrlimit(RLIMIT_FSIZE, &lim);
  }
  const CliResult r = run_in_process(words, dir);
  if (c.file_size_limit > 0) setrlimit(RLIMIT_FSIZE, &old);
  EXPECT_EQ(r.rc, c.rc) << r.err;
  std::vector<std::string> lines;
  std::istringstream err(r.err);
  for (std::string l; std::getline(err, l);) lines.push_back(l);
  ASSERT_FALSE(lines.empty()) << "nothing on stderr";
  EXPECT_EQ(lines.back().rfind("error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count_if(lines.begin(), lines.end(),
                          [](const std::string& l) { return l.rfind("error: ", 0) == 0; }),
            1)
      << r.err;
  for (const std::string& w : c.words)
    EXPECT_NE(lines.back().find(w), std::string::npos) << "'" << w << "' not in: " << lines.back();
  const auto after = files_in(dir, true);
  for (const auto& [name, bytes] : before) {
    const auto it = after.find(name);
    if (it == after.end())
      ADD_FAILURE() << name << " was removed";
    else if (it->second != bytes)
      ADD_FAILURE() << name << " was changed";
  }
  for (const auto& [name, bytes] : after)
    if (!before.count(name)) ADD_FAILURE() << name << " was added";
}

std::vector<BadCase> corpus() {
  auto mkdir = [](const std::string& name) {
    return [name](const fs::path& d) { fs::create_directories(d / name); };
  };
  return {
      // Options and numbers.
      {"mesh --case nosuch -o x.h5", {"unknown case", "'nosuch'"}},
      {"mesh --case plate --param zz=1 -o x.h5", {"zz"}},
      {"mesh --case plate --param c -o x.h5", {"--param 'c'", "NAME=VALUE"}},
      {"mesh --case plate --param c=abc -o x.h5", {"--param 'c=abc'", "'abc' is not a number"}},
      {"mesh --case plate --param c=inf -o x.h5", {"'inf' is not a finite number"}},
      {"mesh --case plate --metric-iso nan -o x.h5", {"--metric-iso", "'nan'"}},
      {"mesh --case plate --metric-iso 0 -o x.h5", {"--metric-iso", "must be > 0", "'0'"}},
      {"mesh --case plate --metric-iso abc -o x.h5", {"--metric-iso", "'abc' is not a number"}},
      {"mesh --case plate --metric-iso -1 -o x.h5", {"--metric-iso", "'-1'"}},
      {"mesh --case plate --metric-iso 1e400 -o x.h5", {"--metric-iso", "'1e400' is out of the range"}},
      {"mesh --case plate --metric-const 100,-4,1,0,0,0 -o x.h5", {"-4"}},
      {"mesh --case plate --metric-const 1,1,nan,0,0,0 -o x.h5", {"--metric-const", "'nan'"}},
      {"mesh --case plate --metric-const 1,1,1 -o x.h5", {"--metric-const"}},
      {"mesh --case plate --gradation -1 -o x.h5", {"--gradation", "0 or >= 1", "'-1'"}},
      {"mesh --case plate --metric-iso 0.3 --complexity 300 -o x.h5", {"--complexity", "--metric-iso"}},
      {"mesh --case plate --metric-iso 0.3 --field u -o x.h5", {"--field", "--metric-iso"}},
      {"mesh --case plate --hmin 2 --hmax 1 -o x.h5", {"--hmin 2", "--hmax 1"}},
      {"mesh --case plate --max-anisotropy 0.5 -o x.h5", {"--max-anisotropy", "'0.5'"}},
      {"mesh --case plate --stage everything -o x.h5", {"--stage", "everything"}},
      {"mesh --case plate --frobnicate -o x.h5", {"--frobnicate"}},
      {"mesh --case plate sphere.geo -o x.h5", {"plate", "sphere.geo", "not both"}},
      {"convert tri.h5 -o q.h5", {"convert needs a metric"}},
      // Outputs.
      {"mesh --case plate -o ''", {"-o/--output", "empty"}},
      {"mesh --case plate -o x.vtk", {"x.vtk", "'.vtk'"}},
      {"mesh --case plate -o nowhere/x.h5", {"nowhere/x.h5", "folder nowhere does not exist"}},
      {"mesh --case plate -o x", {"unsupported output format"}},
      {"convert tri.h5 --case plate -o tri.h5", {"tri.h5", "overwrite the input"}},
      {"mesh --case plate -o y.h5", {"y.h5", "not a regular file"}, 1, mkdir("y.h5")},
      {"mesh --case plate -o z.h5", {"z.xdmf", "not a regular file"}, 1, mkdir("z.xdmf")},
      {"mesh --case plate --picture -o w.h5", {"w.png", "not a regular file"}, 1, mkdir("w.png")},
      {"mesh --case plate -o f.h5",
       {"f.h5", "not a regular file"},
       1,
       [](const fs::path& d) { ASSERT_EQ(::mkfifo((d / "f.h5").c_str(), 0600), 0); }},
      // Full disk (a file-size limit): the existing outputs stay as they were.
      {"mesh --case plate --metric-iso 0.02 -o x.h5", {"x.h5", "file-size limit"}, 1, {}, 40000},
      {"mesh --case plate --metric-iso 0.02 --stage background -o m.msh",
       {"m.msh", "incomplete"},
       1,
       {},
       40000},
      {"convert tri.h5 --case plate -o m.msh", {"m.msh", "incomplete"}, 1, {}, 20000},
      // The .h5, .xdmf and report fit, the picture does not: none of them replaces the old.
      {"mesh --case plate --metric-iso 0.05 --picture -o x.h5", {"x.png"}, 1, {}, 200000},
      // Geometry files.
      {"mesh nothere.step --metric-iso 1 -o x.h5", {"nothere.step", "no such file"}},
      {"mesh folder.step --metric-iso 1 -o x.h5", {"folder.step", "is a directory"}},
      {"mesh model.stl --metric-iso 1 -o x.h5", {"model.stl", "'.stl'"}},
      {"mesh g.igs --metric-iso 1 -o x.h5", {"g.igs", "no geometry could be read"}},
      {"mesh g.brep --metric-iso 1 -o x.h5", {"g.brep", "no geometry could be read"}},
      {"mesh g.step --metric-iso 1 -o x.h5", {"g.step"}},
      {"mesh points.geo --metric-iso 1 -o x.h5", {"points.geo", "no surface", "2 points, 1 curve"}},
      {"mesh evil.geo --metric-iso 0.5 -o x.h5", {"evil.geo:2", "SystemCall", "--trust-geo"}},
      {"mesh exit.geo --metric-iso 0.5 -o x.h5", {"exit.geo:3", "Exit"}},
      {"mesh --case plate --metric-iso 1e-9 -o x.h5", {"quads", "--max-quads"}},
      {"mesh --case plate --metric-const 1e12,1e12,1e12,0,0,0 -o x.h5", {"quads", "--max-quads"}},
      // Triangulations.
      {"convert nan.msh --metric-iso 0.2 -o q.h5", {"nan.msh", "non-finite coordinate", "nan"}},
      {"convert huge.msh --metric-iso 0.2 -o q.h5", {"huge.msh", "1000000000000 nodes"}},
      {"convert twice.h5 --metric-iso 0.2 -o q.h5", {"twice.h5", "same point"}},
      {"convert odd.h5 --metric-iso 0.2 -o q.h5", {"9"}},
      {"convert folder.step --metric-iso 0.2 -o q.h5", {"folder.step", "is a directory"}},
      {"convert text.h5 --metric-iso 0.2 -o q.h5", {"text.h5", "not an HDF5 file"}},
      // Prior solutions.
      {"adapt prior_nan.h5 --field u --complexity 100 -o next.h5", {"prior_nan.h5"}},
      {"adapt prior.h5 --field pressure --complexity 100 -o next.h5", {"pressure"}},
      {"adapt prior.h5 --complexity 100 -o next.h5", {"--field"}},
      {"adapt prior.h5 --field u --complexity 0 -o next.h5", {"--complexity", "'0'"}},
      {"adapt prior.h5 --field u --p 3 -o next.h5", {"--p", "3"}},
      {"adapt nothere.xdmf --field u -o next.h5", {"nothere.xdmf", "no such file"}},
      {"adapt trunc.h5 --field u -o next.h5", {"trunc.h5"}},
      {"adapt bad.xdmf --field u -o next.h5", {"bad.xdmf", "not valid XML"}},
      {"adapt folder.step --field u -o next.h5", {"folder.step", "is a directory"}},
      {"quality nothere.h5", {"nothere.h5", "no such file"}},
      {"quality text.h5", {"text.h5", "not an HDF5 file"}},
  };
}

TEST(BadInputCorpus, EveryCaseIsOneLineAndLeavesEveryFileAsItWas) {
  std::signal(SIGXFSZ, SIG_IGN);  // as the aniquad executable does: a write past the limit fails
  const fs::path root = test_dir();
  const fs::path base = root / "base";
  fs::create_directories(base);
  make_base(base);
  ASSERT_FALSE(HasFatalFailure());
  const std::vector<BadCase> cases = corpus();
  EXPECT_GE(cases.size(), 40u);
  for (std::size_t i = 0; i < cases.size(); ++i)
    run_case(cases[i], base, root / ("case" + std::to_string(i)));
  EXPECT_FALSE(fs::exists(root / "base" / "ran")) << "a .geo command ran";
}

}  // namespace
}  // namespace aniquad::test
