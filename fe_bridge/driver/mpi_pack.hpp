#pragma once
// Byte packing of what the MPI driver moves between ranks: patch meshes and patch reports.
#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "fe_bridge/api/api.hpp"
#include "mesher/core/mesh.hpp"

namespace aniquad {

class Packer {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    // resize + memcpy: GCC 12 warns (falsely, -Wstringop-overflow) on insert into an empty vector
    const std::size_t at = bytes.size();
    bytes.resize(at + sizeof(T));
    std::memcpy(bytes.data() + at, &v, sizeof(T));
  }
  template <int R, int C>
  void put(const Eigen::Matrix<double, R, C>& m) {
    for (int i = 0; i < R * C; ++i) put(m.data()[i]);
  }
  template <class T>
  void put_vec(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    for (const T& x : v) put(x);
  }
  void put_str(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    bytes.insert(bytes.end(), s.begin(), s.end());
  }
  std::vector<char> bytes;
};

class Unpacker {
 public:
  Unpacker(const char* data, std::size_t n) : p_(data), end_(data + n) {}
  template <class T>
  T get() {
    if constexpr (std::is_base_of_v<Eigen::MatrixBase<T>, T>) {
      T m;
      for (int i = 0; i < T::SizeAtCompileTime; ++i) m.data()[i] = get<double>();
      return m;
    } else {
      return get_raw<T>();
    }
  }
  template <class T>
  T get_raw() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    need(sizeof(T));
    std::memcpy(&v, p_, sizeof(T));
    p_ += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> get_vec() {
    const auto n = get<std::uint64_t>();
    std::vector<T> v;
    v.reserve(n);
    for (std::uint64_t i = 0; i < n; ++i) v.push_back(get<T>());
    return v;
  }
  [[nodiscard]] bool done() const { return p_ >= end_; }
  std::string get_str() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s(p_, p_ + n);
    p_ += n;
    return s;
  }

 private:
  void need(std::size_t n) const;
  const char* p_;
  const char* end_;
};

void pack_mesh(Packer& pk, const Mesh& m);  ///< m must be compacted
[[nodiscard]] Mesh unpack_mesh(Unpacker& up);
void pack_report(Packer& pk, const PatchReport& r);
[[nodiscard]] PatchReport unpack_report(Unpacker& up);

}  // namespace aniquad
