// OpStatus names and the refusal path shared by every apply_….
#include "mesher/core/ops.hpp"

#include <atomic>
#include <stdexcept>
#include <string>

#include "mesher/core/ops_util.hpp"
#include "mesher/core/validate.hpp"

namespace aniquad {

const char* to_string(OpStatus s) {
  switch (s) {
    case OpStatus::Ok:
      return "Ok";
    case OpStatus::Deleted:
      return "Deleted";
    case OpStatus::BoundaryEdge:
      return "BoundaryEdge";
    case OpStatus::BoundaryNode:
      return "BoundaryNode";
    case OpStatus::NotTriangles:
      return "NotTriangles";
    case OpStatus::NotConvex:
      return "NotConvex";
    case OpStatus::WouldInvert:
      return "WouldInvert";
    case OpStatus::LinkCondition:
      return "LinkCondition";
    case OpStatus::EdgeExists:
      return "EdgeExists";
    case OpStatus::WrongValence:
      return "WrongValence";
    case OpStatus::NotFound:
      return "NotFound";
    case OpStatus::Locked:
      return "Locked";
    case OpStatus::NoProgress:
      return "NoProgress";
    case OpStatus::NotSimple:
      return "NotSimple";
    case OpStatus::TooLarge:
      return "TooLarge";
  }
  return "Unknown";
}

namespace ops_util {
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

void refuse(const char* op, const std::string& what, OpStatus s) {
  throw std::logic_error(std::string(op) + ": " + what + " refused by its check (" + to_string(s) + ")");
}

void paranoid_check(const Mesh& m, const char* op) {
  if (!paranoid()) return;
  const ValidationReport rep =
      validate(m, {.check_orientation = true, .check_classification = false, .strict_quads = false});
  if (!rep.ok()) throw std::logic_error(std::string(op) + " left an invalid mesh:\n" + rep.summary());
}
}  // namespace ops_util

namespace {
#ifdef ANIQUAD_PARANOID
std::atomic<bool> g_paranoid{true};
#else
std::atomic<bool> g_paranoid{false};
#endif
}  // namespace

void set_paranoid(bool on) {
  g_paranoid.store(on, std::memory_order_relaxed);
}

bool paranoid() {
  return g_paranoid.load(std::memory_order_relaxed);
}

void validate_if_paranoid(const Mesh& m, const char* op) {
  ops_util::paranoid_check(m, op);
}

}  // namespace aniquad
