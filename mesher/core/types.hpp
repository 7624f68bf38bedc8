#pragma once
// Basic numeric types and typed handles shared by every module.
#include <Eigen/Core>
#include <compare>
#include <cstdint>
#include <functional>

namespace aniquad {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;

/// A typed index. Invalid when idx < 0. Ordered by index, so ties can break on ids.
template <class Tag>
struct Handle {
  std::int32_t idx = -1;
  constexpr Handle() = default;
  constexpr explicit Handle(std::int32_t i) : idx(i) {}
  [[nodiscard]] constexpr bool is_valid() const { return idx >= 0; }
  constexpr auto operator<=>(const Handle&) const = default;
};

using NodeH = Handle<struct NodeTag>;
using HalfedgeH = Handle<struct HalfedgeTag>;
using EdgeH = Handle<struct EdgeTag>;
using FaceH = Handle<struct FaceTag>;

}  // namespace aniquad

template <class Tag>
struct std::hash<aniquad::Handle<Tag>> {
  std::size_t operator()(const aniquad::Handle<Tag>& h) const noexcept {
    return std::hash<std::int32_t>{}(h.idx);
  }
};
