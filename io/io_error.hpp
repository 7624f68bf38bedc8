#pragma once
// The one exception type io/ throws: a file could not be written or read. The message is
// one line naming the file, the dataset (if any) and the problem.
#include <stdexcept>
#include <string>

namespace aniquad::io {

class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace aniquad::io
