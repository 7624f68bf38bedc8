#pragma once
// The typed exception every Gmsh failure is turned into (Gmsh itself throws std::string).
#include <stdexcept>
#include <string>

namespace aniquad {

/// A Gmsh call failed, or a Gmsh-backed input (file, model) is invalid. The message names the
/// file and/or the (dim, tag) entity concerned, then Gmsh's own text.
class GmshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace aniquad
