#pragma once
// Internal to io/: RAII handles and checked helpers over the HDF5 C API. Every failure
// becomes an IoError naming the file, the dataset and HDF5's innermost reason.
#include <hdf5.h>

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "io/io_error.hpp"

namespace aniquad::io::h5 {

/// Owns one hid_t and closes it with the matching H5?close.
class Hid {
 public:
  Hid() = default;
  explicit Hid(hid_t id) : id_(id) {}
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  Hid(Hid&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)) {}
  Hid& operator=(Hid&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  ~Hid() { reset(); }
  void reset();
  /// Gives the id up without closing it (after a close that failed: HDF5 1.10 crashes when a
  /// file whose close failed is closed again).
  hid_t release() { return std::exchange(id_, H5I_INVALID_HID); }
  [[nodiscard]] hid_t get() const { return id_; }
  [[nodiscard]] bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

/// While alive, a watchdog thread calls the handler of io::set_read_time_limit when the read
/// of `path` outlives its limit (nothing when no handler is set or `path` is empty).
class ReadWatchdog {
 public:
  explicit ReadWatchdog(const std::string& path);
  ReadWatchdog(const ReadWatchdog&) = delete;
  ReadWatchdog& operator=(const ReadWatchdog&) = delete;
  ~ReadWatchdog();

 private:
  struct State;
  std::shared_ptr<State> state_;
};

/// Silences HDF5's automatic error-stack printing while alive, restoring the old handler.
class QuietErrors {
 public:
  QuietErrors();
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;
  ~QuietErrors();

 private:
  H5E_auto2_t old_func_ = nullptr;
  void* old_data_ = nullptr;
};

/// The innermost description on HDF5's current error stack ("" when empty); clears it.
[[nodiscard]] std::string last_error();

/// Throws IoError("<file>: <what>: <hdf5 reason>") if id < 0, else returns it wrapped.
Hid check(hid_t id, const std::string& file, const std::string& what);
/// Throws as above if status < 0.
void check(herr_t status, const std::string& file, const std::string& what);

/// Opens an existing file read-only with the sec2 driver (no MPI needed); checks it is HDF5.
Hid open_read(const std::string& path);

/// Whether `path` (e.g. "/Mesh/metric") names an existing link in the file.
[[nodiscard]] bool exists(hid_t file, const std::string& path);

/// A dataset read into memory, converted to the native type asked for.
template <class T>
struct Array {
  std::vector<hsize_t> dims;
  std::vector<T> values;
  [[nodiscard]] std::size_t rows() const { return dims.empty() ? 1 : dims[0]; }
};

/// Reads a whole numeric dataset. Checks the type class (integer or float, as T), the rank
/// (`ranks` lists what is allowed) and, for float T, that every value is finite.
Array<double> read_doubles(hid_t file, const std::string& file_name, const std::string& path,
                           std::vector<int> ranks);
Array<std::int64_t> read_ints(hid_t file, const std::string& file_name, const std::string& path,
                              std::vector<int> ranks);

/// Reads a 1-D dataset of fixed-length strings (at most 4096 bytes each; trailing NULs cut).
std::vector<std::string> read_fixed_strings(hid_t file, const std::string& file_name,
                                            const std::string& path);

/// Checks dims == want (want[i] < 0 means any); throws "<file>: <path>: shape AxB, expected …".
void expect_shape(const std::vector<hsize_t>& dims, const std::vector<long long>& want,
                  const std::string& file_name, const std::string& path);

/// Formats dims as "9x3".
[[nodiscard]] std::string shape_str(const std::vector<hsize_t>& dims);

/// Reads all string attributes of an object (others are skipped).
[[nodiscard]] std::vector<std::pair<std::string, std::string>> read_string_attributes(
    hid_t obj, const std::string& file_name);

}  // namespace aniquad::io::h5
