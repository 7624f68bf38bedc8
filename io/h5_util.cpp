#include "io/h5_util.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <new>

#include "mesher/core/input_file.hpp"

namespace aniquad::io::h5 {

void Hid::reset() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE:
      H5Fclose(id_);
      break;
    case H5I_GROUP:
      H5Gclose(id_);
      break;
    case H5I_DATASET:
      H5Dclose(id_);
      break;
    case H5I_DATASPACE:
      H5Sclose(id_);
      break;
    case H5I_DATATYPE:
      H5Tclose(id_);
      break;
    case H5I_ATTR:
      H5Aclose(id_);
      break;
    case H5I_GENPROP_LST:
      H5Pclose(id_);
      break;
    default:
      break;
  }
  id_ = H5I_INVALID_HID;
}

QuietErrors::QuietErrors() {
  H5Eget_auto2(H5E_DEFAULT, &old_func_, &old_data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

QuietErrors::~QuietErrors() {
  H5Eset_auto2(H5E_DEFAULT, old_func_, old_data_);
}

namespace {
herr_t innermost(unsigned n, const H5E_error2_t* err, void* out) {
  // Walking upward, n == 0 is the most specific entry of the stack.
  if (n == 0 && err->desc != nullptr) *static_cast<std::string*>(out) = err->desc;
  return 0;
}
}  // namespace

std::string last_error() {
  std::string desc;
  hid_t stack = H5Eget_current_stack();
  if (stack < 0) return desc;
  H5Ewalk2(stack, H5E_WALK_UPWARD, innermost, &desc);
  H5Eclose_stack(stack);
  // The file drivers' messages span lines and carry buffers and offsets ("file write failed:
  // time = …\n, filename = …, errno = 28, error message = 'No space left on device', …"): keep
  // the system's words, on one line.
  const std::string key = "error message = '";
  if (const auto at = desc.find(key); at != std::string::npos) {
    const auto end = desc.find('\'', at + key.size());
    if (end != std::string::npos) desc = desc.substr(at + key.size(), end - at - key.size());
  }
  std::replace(desc.begin(), desc.end(), '\n', ' ');
  return desc;
}

namespace {
[[noreturn]] void fail(const std::string& file, const std::string& what) {
  const std::string why = last_error();
  throw IoError(why.empty() ? fmt::format("{}: {}", file, what)
                            : fmt::format("{}: {} ({})", file, what, why));
}
}  // namespace

Hid check(hid_t id, const std::string& file, const std::string& what) {
  if (id < 0) fail(file, what);
  return Hid(id);
}

void check(herr_t status, const std::string& file, const std::string& what) {
  if (status < 0) fail(file, what);
}

Hid open_read(const std::string& path) {
  if (const std::string why = unreadable_reason(path); !why.empty())
    throw IoError(fmt::format("{}: {}", path, why));
  const htri_t is_h5 = H5Fis_hdf5(path.c_str());
  if (is_h5 == 0) throw IoError(fmt::format("{}: not an HDF5 file", path));
  if (is_h5 < 0) fail(path, "cannot open as HDF5");
  Hid fapl = check(H5Pcreate(H5P_FILE_ACCESS), path, "file access list");
  check(H5Pset_fapl_sec2(fapl.get()), path, "sec2 driver");
  return check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()), path,
               "cannot open (truncated or corrupt HDF5 file)");
}

bool exists(hid_t file, const std::string& path) {
  // H5Lexists needs every intermediate group to exist, so test the path piece by piece.
  std::size_t pos = 0;
  while (pos != std::string::npos) {
    pos = path.find('/', pos + 1);
    const std::string part = path.substr(0, pos);
    if (part.empty() || part == "/") continue;
    if (H5Lexists(file, part.c_str(), H5P_DEFAULT) <= 0) {
      (void)last_error();
      return false;
    }
  }
  return true;
}

std::string shape_str(const std::vector<hsize_t>& dims) {
  if (dims.empty()) return "scalar";
  std::string s;
  for (std::size_t i = 0; i < dims.size(); ++i) {
    if (i > 0) s += 'x';
    s += std::to_string(dims[i]);
  }
  return s;
}

void expect_shape(const std::vector<hsize_t>& dims, const std::vector<long long>& want,
                  const std::string& file_name, const std::string& path) {
  bool ok = dims.size() == want.size();
  for (std::size_t i = 0; ok && i < want.size(); ++i)
    ok = want[i] < 0 || dims[i] == static_cast<hsize_t>(want[i]);
  if (ok) return;
  std::string w;
  for (std::size_t i = 0; i < want.size(); ++i) {
    if (i > 0) w += 'x';
    w += want[i] < 0 ? std::string("*") : std::to_string(want[i]);
  }
  throw IoError(fmt::format("{}: {}: shape {}, expected {}", file_name, path, shape_str(dims), w));
}

namespace {
template <class T>
Array<T> read_numeric(hid_t file, const std::string& file_name, const std::string& path,
                      const std::vector<int>& ranks, bool want_float) {
  if (!exists(file, path)) throw IoError(fmt::format("{}: {}: missing dataset", file_name, path));
  Hid ds = check(H5Dopen2(file, path.c_str(), H5P_DEFAULT), file_name, path + ": cannot open dataset");
  Hid type = check(H5Dget_type(ds.get()), file_name, path + ": cannot read type");
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_INTEGER && !(want_float && cls == H5T_FLOAT))
    throw IoError(
        fmt::format("{}: {}: expected {} data", file_name, path, want_float ? "numeric" : "integer"));
  Hid space = check(H5Dget_space(ds.get()), file_name, path + ": cannot read dataspace");
  const int nd = H5Sget_simple_extent_ndims(space.get());
  if (nd < 0) fail(file_name, path + ": cannot read dataspace");
  Array<T> a;
  a.dims.resize(static_cast<std::size_t>(nd));
  H5Sget_simple_extent_dims(space.get(), a.dims.data(), nullptr);
  bool rank_ok = false;
  for (int r : ranks) rank_ok = rank_ok || r == nd;
  if (!rank_ok)
    throw IoError(fmt::format("{}: {}: shape {} has the wrong rank", file_name, path, shape_str(a.dims)));
  hsize_t n = 1;
  for (hsize_t d : a.dims) n *= d;
  try {
    a.values.resize(static_cast<std::size_t>(n));
  } catch (const std::bad_alloc&) {
    throw IoError(fmt::format("{}: {}: shape {} is too large", file_name, path, shape_str(a.dims)));
  }
  if (n == 0) return a;
  const hid_t mem = want_float ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
  check(H5Dread(ds.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.values.data()), file_name,
        path + ": cannot read data (truncated or corrupt file)");
  return a;
}
}  // namespace

Array<double> read_doubles(hid_t file, const std::string& file_name, const std::string& path,
                           std::vector<int> ranks) {
  Array<double> a = read_numeric<double>(file, file_name, path, ranks, true);
  for (std::size_t i = 0; i < a.values.size(); ++i)
    if (!std::isfinite(a.values[i]))
      throw IoError(
          fmt::format("{}: {}: non-finite value {} at flat index {}", file_name, path, a.values[i], i));
  return a;
}

Array<std::int64_t> read_ints(hid_t file, const std::string& file_name, const std::string& path,
                              std::vector<int> ranks) {
  return read_numeric<std::int64_t>(file, file_name, path, ranks, false);
}

std::vector<std::string> read_fixed_strings(hid_t file, const std::string& file_name,
                                            const std::string& path) {
  Hid ds = check(H5Dopen2(file, path.c_str(), H5P_DEFAULT), file_name, path + ": cannot open");
  Hid type = check(H5Dget_type(ds.get()), file_name, path + ": type");
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) != 0)
    throw IoError(file_name + ": " + path + ": not fixed-length strings");
  const std::size_t width = H5Tget_size(type.get());
  if (width == 0 || width > 4096)
    throw IoError(fmt::format("{}: {}: strings of {} bytes (at most 4096)", file_name, path, width));
  Hid space = check(H5Dget_space(ds.get()), file_name, path + ": dataspace");
  if (H5Sget_simple_extent_ndims(space.get()) != 1) throw IoError(file_name + ": " + path + ": not 1-D");
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space.get(), &n, nullptr);
  if (n > (std::size_t{1} << 24)) throw IoError(fmt::format("{}: {}: {} strings", file_name, path, n));
  std::string buf(static_cast<std::size_t>(n) * width, '\0');
  if (n > 0)
    check(H5Dread(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), file_name,
          path + ": cannot read");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n; ++i) {
    std::string v = buf.substr(i * width, width);
    out.push_back(v.substr(0, v.find('\0')));
  }
  return out;
}

namespace {
struct AttrCtx {
  std::string file;
  std::vector<std::pair<std::string, std::string>> out;
};

herr_t read_one_attr(hid_t obj, const char* name, const H5A_info_t*, void* data) {
  auto& ctx = *static_cast<AttrCtx*>(data);
  Hid attr(H5Aopen(obj, name, H5P_DEFAULT));
  if (!attr.valid()) return 0;
  Hid type(H5Aget_type(attr.get()));
  if (!type.valid() || H5Tget_class(type.get()) != H5T_STRING) return 0;
  Hid space(H5Aget_space(attr.get()));
  if (H5Sget_simple_extent_npoints(space.get()) != 1) return 0;
  std::string value;
  if (H5Tis_variable_str(type.get()) > 0) {
    Hid mem(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));  // HDF5 will not convert ASCII <-> UTF-8
    char* s = nullptr;
    if (H5Aread(attr.get(), mem.get(), &s) < 0) return 0;
    value = s != nullptr ? s : "";
    H5free_memory(s);
  } else {
    const std::size_t size = H5Tget_size(type.get());
    std::string buf(size, '\0');
    if (H5Aread(attr.get(), type.get(), buf.data()) < 0) return 0;
    value = buf.substr(0, buf.find('\0'));
  }
  ctx.out.emplace_back(name, value);
  return 0;
}
}  // namespace

std::vector<std::pair<std::string, std::string>> read_string_attributes(hid_t obj,
                                                                        const std::string& file_name) {
  AttrCtx ctx{file_name, {}};
  hsize_t idx = 0;
  check(H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, &idx, read_one_attr, &ctx), file_name,
        "cannot read root attributes");
  return ctx.out;
}

}  // namespace aniquad::io::h5
