// Outputs are all-or-nothing (fe_bridge/driver/staging.hpp): a signal while the files are written
// leaves the earlier outputs as they were and no temporary behind; a kill between the renames
// never leaves a new .h5 under an old .xdmf. Also: --json gives an error object on stdout, and a
// metric that cannot do what was asked says so.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "io/read_mesh.hpp"
#include "io/write_h5.hpp"
#include "tests/fe_bridge/cli_util.hpp"

namespace aniquad::test {
namespace {
namespace fs = std::filesystem;

/// `aniquad -q mesh --case plate ARGS` with ANIQUAD_TEST_SIGNAL=SPEC; its exit status in ./rc.
std::string killed(const std::string& spec, const std::string& args) {
  return "ANIQUAD_TEST_SIGNAL=" + spec + " '" + ANIQUAD_EXE + "' -q mesh --case plate " + args +
         " > run.out 2> run.err; echo $? > rc; true";
}

// ANIQUAD_TEST_SIGNAL raises the signal with every new file written and none moved yet
// (the window in which a SIGTERM or Ctrl-C used to leave a 9–20 MB .tmp).
TEST(Staging, SignalWhileWritingLeavesEveryOutputAsItWas) {
  const auto dir = test_dir();
  ASSERT_EQ(run_aniquad("-q mesh --case plate --picture -o x.h5", dir).rc, 0);
  const auto before = files_in(dir);
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) {
    SCOPED_TRACE(sig);
    (void)run_shell(killed("staged:" + std::to_string(sig), "--picture --metric-iso 0.05 -o x.h5"), dir);
    EXPECT_EQ(std::stoi(slurp(dir / "rc")), 128 + sig) << slurp(dir / "run.err");  // killed by it, as before
    for (const char* f : {"rc", "run.out", "run.err"}) fs::remove(dir / f);
    EXPECT_EQ(files_in(dir), before);
  }
  // Without the signal the same run replaces the outputs, all of them.
  ASSERT_EQ(run_aniquad("-q mesh --case plate --picture --metric-iso 0.05 -o x.h5", dir).rc, 0);
  const auto after = files_in(dir);
  ASSERT_EQ(after.size(), before.size());
  for (const auto& [name, bytes] : before) EXPECT_NE(after.at(name), bytes) << name;
}

// A signal the process ignores stays ignored while the outputs are staged (nohup's SIGHUP):
// the run goes on and puts its files in place.
TEST(Staging, AnIgnoredSignalStaysIgnored) {
  const auto dir = test_dir();
  (void)run_shell("trap '' HUP; " + killed("staged:1", "--metric-iso 0.05 -o x.h5"), dir);
  EXPECT_EQ(slurp(dir / "rc"), "0\n") << slurp(dir / "run.err");
  EXPECT_TRUE(fs::exists(dir / "x.xdmf"));
  EXPECT_GT(io::read_h5_mesh((dir / "x.h5").string()).quads.size(), 100u);
}

// kill -9 after the .h5 moved and before the .xdmf: the old .xdmf is already gone, so no
// reader pairs the new datasets with the old sizes (meshio read 79,415 declared quads of
// 171,082 stored without complaint). The new .h5 is complete; the stage folder stays (hidden).
TEST(Staging, KillBetweenTheRenamesLeavesNoMismatchedPair) {
  const auto dir = test_dir();
  ASSERT_EQ(run_aniquad("-q mesh --case plate -o x.h5", dir).rc, 0);
  const std::size_t old_quads = io::read_h5_mesh((dir / "x.h5").string()).quads.size();
  (void)run_shell(killed("commit:9", "--metric-iso 0.05 -o x.h5"), dir);
  EXPECT_EQ(std::stoi(slurp(dir / "rc")), 137) << slurp(dir / "run.err");
  EXPECT_FALSE(fs::exists(dir / "x.xdmf")) << "an .xdmf beside the new .h5";
  const OutputMesh m = io::read_h5_mesh((dir / "x.h5").string());
  EXPECT_NE(m.quads.size(), old_quads);
  EXPECT_GT(m.quads.size(), 100u);
  // The next run puts a consistent pair in place.
  ASSERT_EQ(run_aniquad("-q mesh --case plate --metric-iso 0.05 -o x.h5", dir).rc, 0);
  EXPECT_TRUE(fs::exists(dir / "x.xdmf"));
  const io::Solution s = io::read_solution((dir / "x.xdmf").string());
  EXPECT_EQ(s.mesh.n_cells(), m.quads.size());
}

// With --json a failure is also an object on stdout, with the exit code.
TEST(Staging, JsonErrorIsAnObjectOnStdout) {
  const auto dir = test_dir();
  const CliResult r = run_in_process({"--json", "mesh", "--case", "nosuch", "-o", "x.h5"}, dir);
  EXPECT_EQ(r.rc, 1);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("status"), "error");
  EXPECT_EQ(j.at("exit_code"), 1);
  EXPECT_NE(j.at("error").get<std::string>().find("nosuch"), std::string::npos);
  const CliResult p =
      run_in_process({"--json", "mesh", "--case", "plate", "--metric-iso", "0", "-o", "x.h5"}, dir);
  EXPECT_EQ(p.rc, 1);
  EXPECT_EQ(nlohmann::json::parse(p.out).at("exit_code"), 1);
}

// A constant field has no Hessian: the metric is --hmax everywhere and the run says so (it
// gave 1 quad at --complexity 300 silently), on stderr even with -q and in the JSON summary.
TEST(Staging, ConstantFieldIsAWarning) {
  const auto dir = test_dir();
  io::write_h5(grid_with_field(8, [](double, double) { return 1.0; }), (dir / "prior.h5").string());
  const CliResult r =
      run_in_process({"-q", "adapt", "prior.h5", "--field", "u", "--complexity", "300", "-o", "n.h5"}, dir);
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("warning: field 'u' component 0: Hessian vanishes everywhere"), std::string::npos)
      << r.err;
  const CliResult j = run_in_process(
      {"--json", "adapt", "prior.h5", "--field", "u", "--complexity", "300", "-o", "n.h5"}, dir);
  ASSERT_EQ(j.rc, 0) << j.err;
  const auto w = nlohmann::json::parse(j.out).at("warnings");
  ASSERT_FALSE(w.empty());
  EXPECT_NE(w[0].get<std::string>().find("Hessian vanishes"), std::string::npos);
}

}  // namespace
}  // namespace aniquad::test
