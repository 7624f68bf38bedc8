#pragma once
// The error kinds the command line maps to exit codes (STYLE.md): bad input is 1, a partial
// result 2, a bug 3. Bad input comes as std::invalid_argument, std::runtime_error and their
// subclasses (IoError, GmshError, AdaptError); a broken invariant of aniquad itself as
// InternalError.
#include <stdexcept>
#include <string>

namespace aniquad {

class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& what) : std::logic_error(what) {}
};

}  // namespace aniquad
