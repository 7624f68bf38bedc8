#pragma once
// The few MPI patterns the driver needs. Failure on any rank is agreed collectively before
// anything throws, so that no rank hangs.
#include <mpi.h>

#include <functional>
#include <vector>

#include "fe_bridge/driver/pipeline.hpp"

namespace aniquad {

[[nodiscard]] int mpi_rank(MPI_Comm comm);
[[nodiscard]] int mpi_size(MPI_Comm comm);

/// Runs f on every rank; if it threw on any rank, every rank throws the error of the lowest
/// failing rank (InternalError for a bug, std::runtime_error with the same message otherwise).
void collective(MPI_Comm comm, const std::function<void()>& f);

/// Every rank's bytes, in rank order, on every rank.
[[nodiscard]] std::vector<std::vector<char>> allgather_bytes(MPI_Comm comm, const std::vector<char>& mine);

/// Point-to-point exchange of numbered messages: message i goes from this rank to dest[i]
/// (−1: not sent from here) and is expected from source[i] (−1: not received here); each
/// received one is handed to on_receive(i, bytes).
void exchange_bytes(MPI_Comm comm, const std::vector<std::vector<char>>& outgoing,
                    const std::vector<int>& dest, const std::vector<int>& source,
                    const std::function<void(std::size_t, const std::vector<char>&)>& on_receive);

/// Concatenation of every rank's values on rank 0 (rank order); empty elsewhere.
[[nodiscard]] std::vector<double> gather_doubles(MPI_Comm comm, const std::vector<double>& mine);

/// The pipeline's Team (pipeline.hpp) on the ranks of a communicator.
class MpiTeam final : public Team {
 public:
  explicit MpiTeam(MPI_Comm comm) : comm_(comm) {}
  [[nodiscard]] int rank() const override { return mpi_rank(comm_); }
  [[nodiscard]] int size() const override { return mpi_size(comm_); }
  void collective(const std::function<void()>& f) const override { aniquad::collective(comm_, f); }
  [[nodiscard]] std::vector<std::vector<char>> allgather(const std::vector<char>& mine) const override {
    return allgather_bytes(comm_, mine);
  }
  /// On a one-sided window of rank 0 (MPI_Fetch_and_op in a passive-target epoch; with Open
  /// MPI on one node the window is shared memory, so rank 0 need not be in MPI to serve it).
  [[nodiscard]] std::unique_ptr<Tickets> tickets() const override;

 private:
  MPI_Comm comm_;
};

}  // namespace aniquad
