// Under mpirun -np 2: an error raised on one rank only (a patch that fails on the rank that owns
// it) stops every rank with the same exit code and the same message, and nobody hangs (the
// ctest TIMEOUT). Rank 0 prints the one `error:` line; no output file is written.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "fe_bridge/cli/cli.hpp"

namespace {

int rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

/// Every rank's string, on every rank.
std::vector<std::string> all_strings(const std::string& mine) {
  int size = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int len = static_cast<int>(mine.size());
  std::vector<int> lens(static_cast<std::size_t>(size));
  MPI_Allgather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::vector<int> at(static_cast<std::size_t>(size), 0);
  int total = 0;
  for (int r = 0; r < size; ++r)
    at[static_cast<std::size_t>(r)] = total, total += lens[static_cast<std::size_t>(r)];
  std::string buf(static_cast<std::size_t>(total), '\0');
  MPI_Allgatherv(mine.data(), len, MPI_CHAR, buf.data(), lens.data(), at.data(), MPI_CHAR, MPI_COMM_WORLD);
  std::vector<std::string> out;
  for (int r = 0; r < size; ++r)
    out.push_back(buf.substr(static_cast<std::size_t>(at[static_cast<std::size_t>(r)]),
                             static_cast<std::size_t>(lens[static_cast<std::size_t>(r)])));
  return out;
}

/// An empty folder in the temporary directory (made by rank 0, every rank waits for it).
std::filesystem::path fresh_dir(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / name;
  if (rank() == 0) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return dir;
}

TEST(MpiErrors, AFailureOnOneRankStopsEveryRankWithTheSameError) {
  namespace fs = std::filesystem;
  const fs::path dir = fresh_dir("aniquad_mpi_errors");
  const std::string out = (dir / "n.h5").string();
  // The nozzle's three patches are dealt over both ranks: each is failed in turn, on its owner.
  for (int patch = 1; patch <= 3; ++patch) {
    SCOPED_TRACE("patch " + std::to_string(patch));
    setenv("ANIQUAD_TEST_FAIL_PATCH", std::to_string(patch).c_str(), 1);
    std::string error;
    const int rc = aniquad::cli::run({"-q", "mesh", "--case", "nozzle", "-o", out}, MPI_COMM_WORLD, &error);
    const auto codes = all_strings(std::to_string(rc));
    const auto errors = all_strings(error);
    for (std::size_t r = 0; r < codes.size(); ++r) {
      EXPECT_EQ(codes[r], "1") << "rank " << r;
      EXPECT_EQ(errors[r], errors[0]) << "rank " << r;
    }
    EXPECT_EQ(errors[0].rfind("patch " + std::to_string(patch) + ": failed on purpose", 0), 0u) << errors[0];
    EXPECT_FALSE(fs::exists(out));
    MPI_Barrier(MPI_COMM_WORLD);
  }
  unsetenv("ANIQUAD_TEST_FAIL_PATCH");
  // Without the failure the same job succeeds, so the failures above were the patches'.
  EXPECT_EQ(aniquad::cli::run({"-q", "mesh", "--case", "nozzle", "-o", out}, MPI_COMM_WORLD), 0);
  if (rank() == 0) {
    EXPECT_TRUE(fs::exists(out));
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}),
              4);  // .h5 .xdmf .mesh.xdmf .json
  }
}

TEST(MpiErrors, AFailureOnOneRanksSubPatchStopsEveryRankWithTheSameError) {
  namespace fs = std::filesystem;
  const fs::path dir = fresh_dir("aniquad_mpi_errors_sub");
  const std::string out = (dir / "c.h5").string();
  const std::vector<std::string> job{
      "-q", "mesh", "--case", "cylinder", "--param", "c=0.06", "--subpatch-quads", "3000", "-o", out};
  // The cylinder's one patch in 8 pieces taken by both ranks: pieces 0, 7, then several at
  // once (the error names the lowest failing piece, whatever ranks took them).
  setenv("ANIQUAD_TEST_FAIL_PATCH", "1", 1);
  const std::vector<std::pair<std::string, int>> cases{{"0", 0}, {"7", 7}, {"6,3", 3}, {"7,2,5", 2}};
  for (const auto& [failing, piece] : cases) {
    SCOPED_TRACE("pieces " + failing);
    setenv("ANIQUAD_TEST_FAIL_PIECE", failing.c_str(), 1);
    std::string error;
    const int rc = aniquad::cli::run(job, MPI_COMM_WORLD, &error);
    const auto codes = all_strings(std::to_string(rc));
    const auto errors = all_strings(error);
    for (std::size_t r = 0; r < codes.size(); ++r) {
      EXPECT_EQ(codes[r], "1") << "rank " << r;
      EXPECT_EQ(errors[r], errors[0]) << "rank " << r;
    }
    EXPECT_EQ(errors[0].rfind("patch 1 piece " + std::to_string(piece) + ": failed on purpose", 0), 0u)
        << errors[0];
    EXPECT_FALSE(fs::exists(out));
    MPI_Barrier(MPI_COMM_WORLD);
  }
  unsetenv("ANIQUAD_TEST_FAIL_PIECE");
  unsetenv("ANIQUAD_TEST_FAIL_PATCH");
  EXPECT_EQ(aniquad::cli::run(job, MPI_COMM_WORLD), 0);
  if (rank() == 0) {
    EXPECT_TRUE(fs::exists(out));
  }
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  if (rank() != 0) {  // one rank prints
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int rc = RUN_ALL_TESTS();
  int worst = 0;
  MPI_Allreduce(&rc, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst;
}
