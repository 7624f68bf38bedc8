#pragma once
// A .geo file is a program: Gmsh's parser runs shell commands (SystemCall), ends the process
// (Exit: aniquad exited 0 with nothing written and no message) and starts solvers (OnelabRun).
// check_geo_commands refuses those, in the file and in every file it Includes, unless the
// user trusts it (`--trust-geo`).
#include <string>

namespace aniquad {

/// Throws GmshError "part.geo:12: SystemCall runs a shell command; refused (give --trust-geo
/// to run it)" for the first such command outside comments and strings, in `path` or a file it
/// Includes (relative to the including file), and for an Include that cannot be read.
void check_geo_commands(const std::string& path);

}  // namespace aniquad
