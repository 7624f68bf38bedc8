#include "fe_bridge/driver/staging.hpp"

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "fe_bridge/api/errors.hpp"
#include "fe_bridge/driver/mpi_util.hpp"

namespace aniquad {
namespace {
namespace fs = std::filesystem;

// What the signal handler removes: fixed storage, filled before the handler is installed
// (unlink and rmdir are async-signal-safe; nothing in the handler allocates).
constexpr int kMaxPaths = 64;
constexpr std::size_t kPathLen = 4096;
char g_paths[kMaxPaths][kPathLen];  // NOLINT(cppcoreguidelines-avoid-c-arrays)
char g_dir[kPathLen];               // NOLINT(cppcoreguidelines-avoid-c-arrays)
volatile std::sig_atomic_t g_n_paths = 0;
volatile std::sig_atomic_t g_armed = 0;
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};   // NOLINT(cppcoreguidelines-avoid-c-arrays)
struct sigaction g_previous[3];                         // NOLINT(cppcoreguidelines-avoid-c-arrays)
volatile std::sig_atomic_t g_installed[3] = {0, 0, 0};  // NOLINT(cppcoreguidelines-avoid-c-arrays)

// Removes the stage, puts the handler that was there before back and raises the signal again:
// the process then goes as it would have gone without a stage (the default: it ends).
extern "C" void remove_stage_and_reraise(int sig) {
  if (g_armed != 0) {
    for (int i = 0; i < g_n_paths; ++i) ::unlink(g_paths[i]);
    ::rmdir(g_dir);
  }
  for (std::size_t i = 0; i < std::size(kSignals); ++i)
    if (kSignals[i] == sig) sigaction(sig, &g_previous[i], nullptr);
  std::raise(sig);
}

bool copy_path(char* to, const std::string& from) {
  if (from.size() + 1 > kPathLen) return false;
  std::memcpy(to, from.c_str(), from.size() + 1);
  return true;
}

void arm(const std::string& dir, const std::vector<std::string>& names) {
  g_armed = 0;
  if (!copy_path(g_dir, dir)) return;
  int n = 0;
  for (const std::string& name : names)
    for (const char* suffix : {"", ".tmp", ".tmp.msh"})
      if (n < kMaxPaths && copy_path(g_paths[n], (fs::path(dir) / name).string() + suffix)) ++n;
  g_n_paths = n;
  struct sigaction sa {};
  sa.sa_handler = remove_stage_and_reraise;
  sigemptyset(&sa.sa_mask);
  g_armed = 1;
  for (std::size_t i = 0; i < std::size(kSignals); ++i) {
    // A signal the process ignores (nohup's SIGHUP, SIGINT of a background job) stays ignored.
    sigaction(kSignals[i], nullptr, &g_previous[i]);
    g_installed[i] = g_previous[i].sa_handler != SIG_IGN;
    if (g_installed[i] != 0) sigaction(kSignals[i], &sa, nullptr);
  }
}

void disarm() {
  if (g_armed == 0) return;
  for (std::size_t i = 0; i < std::size(kSignals); ++i)
    if (g_installed[i] != 0) sigaction(kSignals[i], &g_previous[i], nullptr);
  g_armed = 0;
}

/// Test hook: ANIQUAD_TEST_SIGNAL="<point>:<signal number>" raises that signal on rank 0 at
/// `point` ("staged": every file written, before commit; "commit": after the data file moved,
/// before the XDMF), so that the tests can show what a kill leaves, deterministically.
void test_signal(const char* point) {
  const char* spec = std::getenv("ANIQUAD_TEST_SIGNAL");
  if (spec == nullptr) return;
  const std::string s(spec);
  const auto colon = s.find(':');
  if (colon == std::string::npos || s.substr(0, colon) != point) return;
  std::raise(std::atoi(s.c_str() + colon + 1));
}

bool is_xdmf(const std::string& name) {
  return fs::path(name).extension() == ".xdmf";
}

}  // namespace

OutputStage::OutputStage(const std::vector<std::string>& targets, MPI_Comm comm)
    : targets_(targets), comm_(comm), root_(mpi_rank(comm) == 0) {
  if (targets.empty()) throw std::invalid_argument("OutputStage: no target");
  const fs::path first(targets.front());
  target_dir_ = first.parent_path().string();
  for (const std::string& t : targets)
    if (fs::path(t).parent_path().string() != target_dir_)
      throw std::invalid_argument("OutputStage: " + t + " is not in the folder of " + targets.front());
  const fs::path folder = target_dir_.empty() ? fs::path(".") : fs::path(target_dir_);
  std::string name = first.stem().string();
  name.insert(0, 1, '.');
  name += ".aniquad-";
  name += std::to_string(::getpid());
  std::string dir = (folder / name).string();
  if (root_) {  // armed before the folder exists: a signal in between removes what there is
    std::vector<std::string> names;
    for (const std::string& t : targets) {
      names.push_back(fs::path(t).filename().string());
      if (fs::path(t).extension() == ".h5")
        for (const char* sidecar : {".mesh.xdmf", ".background.xdmf"})
          names.push_back(fs::path(t).stem().string() + sidecar);
    }
    arm(dir, names);
  }
  collective(comm_, [&] {
    if (!root_) return;
    std::error_code ec;
    fs::remove_all(dir, ec);
    if (!fs::create_directory(dir, ec) || ec) {
      disarm();
      throw std::runtime_error(targets.front() + ": cannot make the folder " + dir + " for the outputs (" +
                               (ec ? ec.message() : "it exists") + ")");
    }
  });
  int len = static_cast<int>(dir.size());
  MPI_Bcast(&len, 1, MPI_INT, 0, comm_);
  dir.resize(static_cast<std::size_t>(len));
  MPI_Bcast(dir.data(), len, MPI_CHAR, 0, comm_);
  dir_ = dir;
}

OutputStage::~OutputStage() {
  if (!root_) return;
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  disarm();  // after the removal: a signal during it still cleans up
}

std::string OutputStage::path(const std::string& target) const {
  return (fs::path(dir_) / fs::path(target).filename()).string();
}

void OutputStage::write(const std::function<void()>& f) const {
  const std::string from = dir_ + "/", to = target_dir_.empty() ? "" : target_dir_ + "/";
  auto named = [&](const std::string& msg) {
    std::string out;
    std::size_t start = 0;
    for (std::size_t at = msg.find(from); at != std::string::npos; at = msg.find(from, start)) {
      out.append(msg, start, at - start).append(to);
      start = at + from.size();
    }
    return out.append(msg, start, std::string::npos);
  };
  collective(comm_, [&] {
    try {
      f();
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const InternalError& e) {
      throw InternalError(named(e.what()));
    } catch (const std::exception& e) {
      throw std::runtime_error(named(e.what()));
    }
  });
}

void OutputStage::commit() {
  collective(comm_, [&] {
    if (!root_) return;
    const fs::path dest = target_dir_.empty() ? fs::path(".") : fs::path(target_dir_);
    std::vector<std::string> staged;
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.is_regular_file() && e.path().extension() != ".tmp")
        staged.push_back(e.path().filename().string());
    // The data first, the XDMF last; old sidecars go before anything moves.
    std::stable_partition(staged.begin(), staged.end(), [](const std::string& n) { return !is_xdmf(n); });
    std::vector<std::string> sidecars;
    for (const std::string& t : targets_) {
      if (is_xdmf(t)) sidecars.push_back(fs::path(t).filename().string());
      if (fs::path(t).extension() == ".h5") {
        for (const char* sidecar : {".xdmf", ".mesh.xdmf", ".background.xdmf"})
          sidecars.push_back(fs::path(t).stem().string() + sidecar);
      }
    }
    test_signal("staged");
    for (const std::string& s : sidecars) {
      std::error_code ec;
      fs::remove(dest / s, ec);
    }
    for (const std::string& n : staged) {
      if (is_xdmf(n)) test_signal("commit");
      std::error_code ec;
      fs::rename(fs::path(dir_) / n, dest / n, ec);
      if (ec)
        throw std::runtime_error((dest / n).string() +
                                 ": cannot move the new file into place: " + ec.message());
    }
    std::error_code ec;
    fs::remove_all(dir_, ec);
  });
  committed_ = true;  // the destructor disarms
}

}  // namespace aniquad
