#pragma once
// The error kinds the command line maps to exit codes (README "The command line"): bad input is 1, a partial
// result 2, a bug 3. Bad input comes as std::invalid_argument, std::runtime_error and their
// subclasses (IoError, GmshError, AdaptError); a broken invariant of aniquad itself as
// InternalError.
#include <stdexcept>
#include <string>
#include <utility>

namespace aniquad {

class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& what) : std::logic_error(what) {}
};

/// Runs f() on one patch; a metric failure inside (std::domain_error from metric::, which
/// knows no patch) comes out naming the patch: "patch 12: metric::log: …". Other errors pass
/// unchanged (they name their entity themselves).
template <class F>
decltype(auto) on_patch(int patch, F&& f) {
  try {
    return std::forward<F>(f)();
  } catch (const std::domain_error& e) {
    throw std::domain_error("patch " + std::to_string(patch) + ": " + e.what());
  }
}

}  // namespace aniquad
