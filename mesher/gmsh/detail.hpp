#pragma once
// Internal helpers of the Gmsh adapter (include only from mesher/gmsh/*.cpp, after gmsh.h).
#include <cxxabi.h>
#include <gmsh.h>

#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

#include "mesher/core/model_names.hpp"
#include "mesher/gmsh/gmsh_error.hpp"

namespace aniquad::gmsh_detail {

/// The type of the exception being handled, demangled ("Standard_ConstructionError"): what
/// is known of an OpenCASCADE exception (Standard_Failure, not a std::exception) that Gmsh
/// lets through. Call only inside a catch block.
inline std::string current_exception_type() {
  const std::type_info* t = abi::__cxa_current_exception_type();
  if (t == nullptr) return "unknown";
  int status = 0;
  const std::unique_ptr<char, decltype(&std::free)> name(
      abi::__cxa_demangle(t->name(), nullptr, nullptr, &status), &std::free);
  return status == 0 && name ? std::string(name.get()) : std::string(t->name());
}

/// The message of a foreign exception (neither a Gmsh string nor a std::exception).
inline std::string foreign_exception_text() {
  return "Gmsh failed with an OpenCASCADE exception (" + current_exception_type() + ")";
}

/// Runs f(); a std::string thrown by Gmsh becomes a GmshError "<context>: <gmsh text>", and so
/// does an exception of another library (OpenCASCADE's escape Gmsh 4.8's API: without this
/// they ended the process through std::terminate). std::exceptions pass unchanged.
template <class F>
decltype(auto) guarded(const std::string& context, F&& f) {
  try {
    return std::forward<F>(f)();
  } catch (const std::string& e) {
    throw GmshError(context + ": " + e);
  } catch (const std::exception&) {
    throw;
  } catch (...) {
    throw GmshError(context + ": " + foreign_exception_text());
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
  } catch (const std::exception&) {
    throw;
  } catch (...) {
    throw GmshError(std::forward<C>(context)() + ": " + foreign_exception_text());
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

/// The current model's curve and surface names (STEP labels, setEntityName), solid names with
/// their bounding surfaces, and physical groups of dimension 1 and 2 (.geo, .msh), in Gmsh's
/// order; `src` names the file in errors.
[[nodiscard]] std::vector<ModelName> read_names(const std::string& src);

/// Gmsh views (post-processing data) made by one reader or writer, removed on destruction.
struct ViewGuard {
  std::vector<int> tags;
  ViewGuard() = default;
  ViewGuard(const ViewGuard&) = delete;
  ViewGuard& operator=(const ViewGuard&) = delete;
  ~ViewGuard();
};

}  // namespace aniquad::gmsh_detail
