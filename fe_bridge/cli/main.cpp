// The `aniquad` command line: parses into the library's options structs, calls one function
// per stage, catches at main and prints `error: …` on stderr.
// Exit codes (STYLE.md): 0 done, 1 bad input, 2 partial result, 3 bug.
#include <mpi.h>

#include <csignal>

#include "fe_bridge/cli/cli.hpp"
#include "mesher/core/memory.hpp"

int main(int argc, char** argv) {
  aniquad::keep_freed_memory();  // large meshes: see mesher/core/memory.hpp
  // Past a file-size limit (ulimit -f) a write fails with EFBIG and is reported like a full
  // disk, instead of SIGXFSZ killing the process with a core dump.
  std::signal(SIGXFSZ, SIG_IGN);
  MPI_Init(&argc, &argv);
  const int code = aniquad::cli::run(argc, argv, MPI_COMM_WORLD);
  MPI_Finalize();
  return code;
}
