#include "fe_bridge/driver/mpi_util.hpp"

#include <exception>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>

#include "fe_bridge/api/errors.hpp"

namespace aniquad {

int mpi_rank(MPI_Comm comm) {
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}

int mpi_size(MPI_Comm comm) {
  int s = 1;
  MPI_Comm_size(comm, &s);
  return s;
}

void collective(MPI_Comm comm, const std::function<void()>& f) {
  int code = 0;  // 0 ok, 1 bad input, 3 bug
  std::string msg;
  try {
    f();
  } catch (const InternalError& e) {
    code = 3;
    msg = e.what();
  } catch (const std::bad_alloc&) {
    code = 1;
    msg =
        "out of memory: the job needs more than this machine has (give a coarser metric, or a smaller "
        "--max-quads to be told before it starts)";
  } catch (const std::exception& e) {
    code = 1;
    msg = e.what();
  }
  int worst = 0;
  MPI_Allreduce(&code, &worst, 1, MPI_INT, MPI_MAX, comm);
  if (worst == 0) return;
  const int me = code != 0 ? mpi_rank(comm) : mpi_size(comm);
  int first = 0;
  MPI_Allreduce(&me, &first, 1, MPI_INT, MPI_MIN, comm);
  int len = static_cast<int>(msg.size());
  MPI_Bcast(&len, 1, MPI_INT, first, comm);
  MPI_Bcast(&code, 1, MPI_INT, first, comm);
  msg.resize(static_cast<std::size_t>(len));
  MPI_Bcast(msg.data(), len, MPI_CHAR, first, comm);
  if (code == 3) throw InternalError(msg);
  throw std::runtime_error(msg);
}

std::vector<std::vector<char>> allgather_bytes(MPI_Comm comm, const std::vector<char>& mine) {
  const int size = mpi_size(comm);
  int n = static_cast<int>(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(size));
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  std::vector<int> displs(static_cast<std::size_t>(size), 0);
  for (int r = 1; r < size; ++r) displs[r] = displs[r - 1] + counts[r - 1];
  std::vector<char> all(static_cast<std::size_t>(displs[size - 1] + counts[size - 1]));
  MPI_Allgatherv(mine.data(), n, MPI_CHAR, all.data(), counts.data(), displs.data(), MPI_CHAR, comm);
  std::vector<std::vector<char>> out;
  for (int r = 0; r < size; ++r)
    out.emplace_back(all.begin() + displs[r], all.begin() + displs[r] + counts[r]);
  return out;
}

void exchange_bytes(MPI_Comm comm, const std::vector<std::vector<char>>& outgoing,
                    const std::vector<int>& dest, const std::vector<int>& source,
                    const std::function<void(std::size_t, const std::vector<char>&)>& on_receive) {
  std::vector<MPI_Request> reqs;
  std::vector<unsigned long long> sizes(outgoing.size());
  for (std::size_t i = 0; i < outgoing.size(); ++i) {
    if (dest[i] < 0) continue;
    sizes[i] = outgoing[i].size();
    reqs.emplace_back();
    MPI_Isend(&sizes[i], 1, MPI_UNSIGNED_LONG_LONG, dest[i], static_cast<int>(2 * i), comm, &reqs.back());
    reqs.emplace_back();
    MPI_Isend(outgoing[i].data(), static_cast<int>(outgoing[i].size()), MPI_CHAR, dest[i],
              static_cast<int>(2 * i + 1), comm, &reqs.back());
  }
  for (std::size_t i = 0; i < source.size(); ++i) {
    if (source[i] < 0) continue;
    unsigned long long n = 0;
    MPI_Recv(&n, 1, MPI_UNSIGNED_LONG_LONG, source[i], static_cast<int>(2 * i), comm, MPI_STATUS_IGNORE);
    std::vector<char> bytes(n);
    MPI_Recv(bytes.data(), static_cast<int>(n), MPI_CHAR, source[i], static_cast<int>(2 * i + 1), comm,
             MPI_STATUS_IGNORE);
    on_receive(i, bytes);
  }
  MPI_Waitall(static_cast<int>(reqs.size()), reqs.data(), MPI_STATUSES_IGNORE);
}

namespace {

class MpiTickets final : public Tickets {
 public:
  explicit MpiTickets(MPI_Comm comm) {
    const bool root = mpi_rank(comm) == 0;
    long* base = nullptr;
    MPI_Win_allocate(root ? static_cast<MPI_Aint>(sizeof(long)) : 0, sizeof(long), MPI_INFO_NULL, comm, &base,
                     &win_);
    if (root) {
      MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, win_);
      *base = 0;
      MPI_Win_unlock(0, win_);
    }
    MPI_Barrier(comm);
    MPI_Win_lock_all(0, win_);
  }
  MpiTickets(const MpiTickets&) = delete;
  MpiTickets& operator=(const MpiTickets&) = delete;
  ~MpiTickets() override {
    MPI_Win_unlock_all(win_);
    MPI_Win_free(&win_);
  }
  [[nodiscard]] long next() override {
    const long one = 1;
    long ticket = 0;
    MPI_Fetch_and_op(&one, &ticket, MPI_LONG, 0, 0, MPI_SUM, win_);
    MPI_Win_flush(0, win_);
    return ticket;
  }

 private:
  MPI_Win win_ = MPI_WIN_NULL;
};

}  // namespace

std::unique_ptr<Tickets> MpiTeam::tickets() const {
  return std::make_unique<MpiTickets>(comm_);
}

std::vector<double> gather_doubles(MPI_Comm comm, const std::vector<double>& mine) {
  const int size = mpi_size(comm);
  int n = static_cast<int>(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(size));
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  std::vector<int> displs(static_cast<std::size_t>(size), 0);
  for (int r = 1; r < size; ++r) displs[r] = displs[r - 1] + counts[r - 1];
  std::vector<double> all;
  if (mpi_rank(comm) == 0) all.resize(static_cast<std::size_t>(displs[size - 1] + counts[size - 1]));
  MPI_Gatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, 0, comm);
  return all;
}

}  // namespace aniquad
