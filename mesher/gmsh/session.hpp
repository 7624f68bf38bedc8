#pragma once
// RAII ownership of the process-global Gmsh library.
namespace aniquad {

/// Holds Gmsh initialised. The first live session calls gmsh::initialize() (without reading
/// the user's gmshrc) and sets General.Terminal = 0 so that the library never prints; the last
/// one to be destroyed calls gmsh::finalize(). Sessions nest freely (reference counted).
///
/// NOT thread-safe: Gmsh has process-global state (current model, options), so every Gmsh
/// call in the process, sessions included, must come from one thread. Under MPI each rank
/// holds its own session. Throws GmshError if initialisation fails.
class GmshSession {
 public:
  GmshSession();
  ~GmshSession();
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;

  /// Number of live sessions in this process (0 when Gmsh is finalised).
  [[nodiscard]] static int count();
};

}  // namespace aniquad
