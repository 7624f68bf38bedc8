#pragma once
// Why a path cannot be read as an input file, in the words every reader's error uses.
#include <string>

namespace aniquad {

/// "" when `path` is a regular file this process can open for reading; otherwise the reason:
/// "no such file", "is a directory, not a file", "is not a regular file" (a FIFO, a device),
/// "cannot be read (Permission denied)". Readers throw "<path>: <reason>".
[[nodiscard]] std::string unreadable_reason(const std::string& path);

}  // namespace aniquad
