#pragma once
// The command line as a function, so that tests can run it in process.
#include <mpi.h>

#include <string>
#include <vector>

namespace aniquad::cli {

enum ExitCode : int { Done = 0, BadInput = 1, Partial = 2, Bug = 3 };

/// Parses argv and runs the subcommand on every rank of comm. Prints (rank 0) progress per
/// stage and patch on stderr unless --quiet (JSON lines with --json), the summary on stdout
/// (JSON with --json), `error: …` as the last line on stderr. Every rank returns the same
/// code; on failure every rank also has the same message, put in `*error` when given.
int run(int argc, char** argv, MPI_Comm comm, std::string* error = nullptr);

/// Same with the arguments as strings (argv[0] not included).
int run(const std::vector<std::string>& args, MPI_Comm comm, std::string* error = nullptr);

}  // namespace aniquad::cli
