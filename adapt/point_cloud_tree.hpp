#pragma once
// nanoflann's view of a vector of 3D points, and the kd-tree over it: the point location of
// the metric fields stored at mesh nodes or scattered points (internal to adapt/).
#include <nanoflann.hpp>
#include <vector>

#include "mesher/core/types.hpp"

namespace aniquad::adapt {

struct PointCloud {
  const std::vector<Vec3>* pts = nullptr;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return pts->size(); }
  [[nodiscard]] double kdtree_get_pt(std::size_t i, std::size_t d) const {
    return (*pts)[i][static_cast<Eigen::Index>(d)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using PointTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>,
                                                      PointCloud, 3, std::size_t>;

}  // namespace aniquad::adapt
