#pragma once
// Internal helpers of the Gmsh adapter (include only from mesher/gmsh/*.cpp, after gmsh.h).
#include <gmsh.h>

#include <string>
#include <utility>

#include "mesher/gmsh/gmsh_error.hpp"

namespace aniquad::gmsh_detail {

/// Runs f(); a std::string thrown by Gmsh becomes a GmshError "<context>: <gmsh text>".
template <class F>
decltype(auto) guarded(const std::string& context, F&& f) {
  try {
    return std::forward<F>(f)();
  } catch (const std::string& e) {
    throw GmshError(context + ": " + e);
  }
}

/// guarded() for the per-point calls of the inner loops: the context is built (by calling
/// context()) only when Gmsh throws.
template <class C, class F>
decltype(auto) guarded_lazy(C&& context, F&& f) {
  try {
    return std::forward<F>(f)();
  } catch (const std::string& e) {
    throw GmshError(std::forward<C>(context)() + ": " + e);
  }
}

/// "(dim, tag)" for messages.
inline std::string entity(int dim, int tag) {
  // Appended piece by piece: `"(" + std::to_string(…)` trips GCC 12's bogus -Wrestrict.
  std::string s(1, '(');
  s += std::to_string(dim);
  s += ", ";
  s += std::to_string(tag);
  s += ')';
  return s;
}

/// Sets a numeric Gmsh option for the lifetime of the object and restores the old value.
class ScopedOption {
 public:
  ScopedOption(std::string name, double value) : name_(std::move(name)) {
    guarded("option " + name_, [&] {
      gmsh::option::getNumber(name_, old_);
      gmsh::option::setNumber(name_, value);
    });
  }
  ~ScopedOption() {
    try {
      gmsh::option::setNumber(name_, old_);
    } catch (...) {  // restoring a value Gmsh just gave us cannot meaningfully fail
    }
  }
  ScopedOption(const ScopedOption&) = delete;
  ScopedOption& operator=(const ScopedOption&) = delete;

 private:
  std::string name_;
  double old_ = 0.0;
};

/// A fresh, current Gmsh model for the lifetime of the object; on destruction it is removed
/// and the previously current model becomes current again, so callers see no trace of it.
class ScratchModel {
 public:
  explicit ScratchModel(const std::string& purpose);
  ~ScratchModel();
  ScratchModel(const ScratchModel&) = delete;
  ScratchModel& operator=(const ScratchModel&) = delete;
  [[nodiscard]] const std::string& name() const { return name_; }

 private:
  std::string name_;
  std::string previous_;
};

}  // namespace aniquad::gmsh_detail
