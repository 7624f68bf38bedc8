#include "mesher/gmsh/session.hpp"

#include <gmsh.h>

#include "mesher/gmsh/gmsh_error.hpp"

namespace aniquad {
namespace {
// The one piece of process-global state in aniquad: it mirrors Gmsh's own global state,
// which exists once per process whatever we do.
int g_session_count = 0;  // NOLINT(cppcoreguidelines-avoid-non-const-global-variables)
}  // namespace

GmshSession::GmshSession() {
  if (g_session_count == 0) {
    try {
      gmsh::initialize(0, nullptr, /*readConfigFiles=*/false);
      gmsh::option::setNumber("General.Terminal", 0);
    } catch (const std::string& e) {
      throw GmshError("gmsh::initialize failed: " + e);
    }
  }
  ++g_session_count;
}

GmshSession::~GmshSession() {
  if (--g_session_count == 0) {
    try {
      gmsh::finalize();
    } catch (...) {  // a destructor must not throw; finalize has nothing left to report
    }
  }
}

int GmshSession::count() {
  return g_session_count;
}

}  // namespace aniquad
