#include "mesher/core/input_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace aniquad {

std::string unreadable_reason(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return "no such file";
  if (fs::is_directory(st)) return "is a directory, not a file";
  if (!fs::is_regular_file(st)) return "is not a regular file";
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in.good())
    return std::string("cannot be read (") + (errno != 0 ? std::strerror(errno) : "open failed") + ")";
  return {};
}

}  // namespace aniquad
