// The dealing of work items (patches and sub-patches) to ranks: the model of the dynamic
// dealing, the shared tickets under mpirun -np 2, and run_stages giving the ranks' loads by the
// items' real cost rather than their expected quads. Linked into fe_mpi_errors (its main).
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

#include "fe_bridge/driver/mpi_util.hpp"
#include "fe_bridge/driver/pipeline.hpp"
#include "fe_bridge/driver/progress.hpp"

namespace {

using aniquad::deal_dynamically;
using aniquad::deal_patches;

TEST(Dealing, StaticDealingGivesEachItemToTheLeastExpectedLoad) {
  // Largest first: 4 → rank 0, 3 → rank 1, 2 → rank 1 (3 < 4), 1 → rank 0 (4 < 5).
  EXPECT_EQ(deal_patches({4, 3, 2, 1}, 2), (std::vector<int>{0, 1, 1, 0}));
  // Ties: item order, then the lower rank.
  EXPECT_EQ(deal_patches({1, 1, 1}, 2), (std::vector<int>{0, 1, 0}));
  EXPECT_EQ(deal_patches({5, 2}, 4), (std::vector<int>{0, 1}));
}

TEST(Dealing, DynamicDealingGivesEachItemToTheRankFreeFirst) {
  // Taken largest expected first; item 1 takes 10 s, so rank 1 is busy while rank 0 takes the rest.
  EXPECT_EQ(deal_dynamically({4, 3, 2, 1}, {1, 10, 1, 1}, 2), (std::vector<int>{0, 1, 0, 0}));
  // Same seconds as expected cost: the static dealing.
  const std::vector<double> c{7, 1, 3, 3, 2, 9, 4};
  EXPECT_EQ(deal_dynamically(c, c, 3), deal_patches(c, 3));
  // One rank: everything on it.
  EXPECT_EQ(deal_dynamically({1, 2}, {3, 4}, 1), (std::vector<int>{0, 0}));
}

TEST(Dealing, WritersTakeContiguousRunsOfPatchesByExpectedQuads) {
  using aniquad::patch_writers;
  EXPECT_EQ(patch_writers({100, 100, 100, 100, 100, 100}, 2), (std::vector<int>{0, 0, 0, 1, 1, 1}));
  EXPECT_EQ(patch_writers({1000}, 2), (std::vector<int>{1}));  // one patch: its middle on rank 1
  EXPECT_EQ(patch_writers({10, 10, 1000, 10}, 4), (std::vector<int>{0, 0, 2, 3}));
  EXPECT_EQ(patch_writers({5, 5}, 1), (std::vector<int>{0, 0}));
}

TEST(Dealing, SerialTicketsCountFromZero) {
  const aniquad::SerialTeam team;
  const auto t = team.tickets();
  EXPECT_EQ(t->next(), 0);
  EXPECT_EQ(t->next(), 1);
  EXPECT_EQ(t->next(), 2);
  EXPECT_EQ(team.tickets()->next(), 0);  // a fresh counter
}

TEST(Dealing, EveryTicketIsHandedOutOnceOverTheRanks) {
  const aniquad::MpiTeam team(MPI_COMM_WORLD);
  constexpr long kTickets = 2000;
  for (int round = 0; round < 2; ++round) {  // a second counter starts at 0 again
    std::vector<long> mine;
    {
      const auto t = team.tickets();
      for (long k = t->next(); k < kTickets; k = t->next()) mine.push_back(k);
    }
    int n = static_cast<int>(mine.size());
    const int size = team.size();
    std::vector<int> counts(static_cast<std::size_t>(size));
    MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    std::vector<int> at(static_cast<std::size_t>(size), 0);
    for (int r = 1; r < size; ++r) at[r] = at[r - 1] + counts[r - 1];
    std::vector<long> all(static_cast<std::size_t>(at[size - 1] + counts[size - 1]));
    MPI_Allgatherv(mine.data(), n, MPI_LONG, all.data(), counts.data(), at.data(), MPI_LONG, MPI_COMM_WORLD);
    std::sort(all.begin(), all.end());
    std::vector<long> expected(kTickets);
    std::iota(expected.begin(), expected.end(), 0L);
    EXPECT_EQ(all, expected) << "round " << round;
    EXPECT_TRUE(std::is_sorted(mine.begin(), mine.end()));  // each rank's in the order it asked
  }
}

/// Six whole patches of equal expected quads; patch 0 takes two seconds, the others nothing.
class SkewedPatches final : public aniquad::PatchSource {
 public:
  [[nodiscard]] std::vector<int> tags() const override { return {10, 11, 12, 13, 14, 15}; }
  void prepare(aniquad::StagesResult&, const aniquad::ProgressFn&) override {}
  [[nodiscard]] double cost(std::size_t) const override { return 100.0; }
  [[nodiscard]] std::string first_stage() const override { return "background"; }
  [[nodiscard]] aniquad::PatchWork background(std::size_t i) override {
    if (i == 0) std::this_thread::sleep_for(std::chrono::seconds(2));
    aniquad::PatchWork w;
    w.patch = tags()[i];
    w.report.patch = w.patch;
    return w;
  }
  [[nodiscard]] aniquad::ProgressEvent background_event(std::size_t,
                                                        const aniquad::PatchReport&) const override {
    return aniquad::stage_info("background", "");
  }
  void quads(aniquad::PatchWork&) override {}
  [[nodiscard]] bool makes_quads() const override { return false; }
};

TEST(Dealing, TheRankWithTheSlowPatchTakesNoOther) {
  // The static dealing by expected quads would give each of two ranks three patches; taken by
  // tickets, the rank busy with patch 0 for two seconds finds the other five taken.
  const aniquad::MpiTeam team(MPI_COMM_WORLD);
  ASSERT_EQ(team.size(), 2) << "fe_mpi_errors runs under mpirun -np 2 (ctest fe_mpi_errors_np2)";
  SkewedPatches source;
  const aniquad::StagesResult r = aniquad::run_stages(source, team);
  ASSERT_EQ(r.report.patches.size(), 6u);
  const int slow = r.report.patches[0].rank;
  for (std::size_t i = 1; i < 6; ++i) EXPECT_NE(r.report.patches[i].rank, slow) << "patch " << i;
  // Each patch is kept by the rank that made it, in source order.
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(r.owner[i], r.report.patches[i].rank);
  std::vector<int> kept;
  for (const aniquad::PatchWork& w : r.mine) kept.push_back(w.patch);
  EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
  EXPECT_EQ(kept.size(), team.rank() == slow ? 1u : 5u);
  EXPECT_EQ(r.writer, (std::vector<int>{0, 0, 0, 1, 1, 1}));  // written in patch order, by expected quads
}

}  // namespace
