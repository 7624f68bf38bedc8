#pragma once
// The one exception type of adapt/: invalid input (mesh, field or options). Its message is one
// line naming the thing and the value, e.g. "field 'u' has 1021 values, mesh has 1024 nodes".
#include <sstream>
#include <stdexcept>
#include <string>

namespace aniquad::adapt {

class AdaptError : public std::invalid_argument {
 public:
  explicit AdaptError(const std::string& what) : std::invalid_argument(what) {}
};

/// A number as error messages print it (shortest ostream form: 0.5, 1e-06).
inline std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace aniquad::adapt
