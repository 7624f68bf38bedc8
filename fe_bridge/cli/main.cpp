// The `aniquad` command line: parses into the library's options structs, calls one function
// per stage, catches at main and prints `error: …` on stderr.
// Exit codes (README "The command line"): 0 done, 1 bad input, 2 partial result, 3 bug.
#include <fcntl.h>
#include <mpi.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>

#include "fe_bridge/cli/cli.hpp"
#include "fe_bridge/process/process.hpp"

int main(int argc, char** argv) {
  aniquad::keep_freed_memory();  // large meshes: see fe_bridge/process/process.hpp
  aniquad::paranoid_from_environment();
  // Past a file-size limit (ulimit -f) a write fails with EFBIG and is reported like a full
  // disk, instead of SIGXFSZ killing the process with a core dump.
  std::signal(SIGXFSZ, SIG_IGN);
  MPI_Init(&argc, &argv);
  const int code = aniquad::cli::run(argc, argv, MPI_COMM_WORLD);
#if !defined(__SANITIZE_ADDRESS__)  // the sanitizers report at exit: keep stderr open for them
  if (code != aniquad::cli::Done) {
    // After a failed read HDF5 1.10 may print its own shutdown noise ("HDF5: infinite loop
    // closing library" and a list of ids) at MPI_Finalize: the `error:` line stays the last.
    std::fflush(stderr);
    if (const int devnull = ::open("/dev/null", O_WRONLY); devnull >= 0) ::dup2(devnull, STDERR_FILENO);
  }
#endif
  MPI_Finalize();
  return code;
}
