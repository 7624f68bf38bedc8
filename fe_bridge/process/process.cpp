#include "fe_bridge/process/process.hpp"

#include <climits>  // first: brings in the C library's features.h, which defines __GLIBC__

#include "mesher/core/ops.hpp"
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <cstdlib>
#include <string_view>

namespace aniquad {

bool keep_freed_memory() {
  const char* env = std::getenv("ANIQUAD_KEEP_FREED_MEMORY");
  if (env != nullptr && std::string_view(env) == "0") return false;
#if defined(__GLIBC__)
  // mallopt returns 1 on success. M_TRIM_THRESHOLD takes an int: INT_MAX bytes (2 GiB) of free
  // heap top are kept, more than any run here frees at once.
  const bool a = mallopt(M_MMAP_MAX, 0) == 1;
  const bool b = mallopt(M_TRIM_THRESHOLD, INT_MAX) == 1;
  return a && b;
#else
  return false;
#endif
}

bool paranoid_from_environment() {
  const char* env = std::getenv("ANIQUAD_PARANOID");
  if (env != nullptr && std::string_view(env) == "1") set_paranoid(true);
  return paranoid();
}

}  // namespace aniquad
