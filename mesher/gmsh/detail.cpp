#include "mesher/gmsh/detail.hpp"

#include <algorithm>
#include <vector>

namespace aniquad::gmsh_detail {

ScratchModel::ScratchModel(const std::string& purpose) {
  guarded("creating a scratch model for " + purpose, [&] {
    gmsh::model::getCurrent(previous_);
    std::vector<std::string> names;
    gmsh::model::list(names);
    // A name no live model uses, chosen deterministically (no counters, no addresses).
    for (int i = 0;; ++i) {
      name_ = "aniquad_scratch_" + purpose + "_" + std::to_string(i);
      if (std::find(names.begin(), names.end(), name_) == names.end()) break;
    }
    gmsh::model::add(name_);
  });
}

ViewGuard::~ViewGuard() {
  for (int t : tags) try {
      gmsh::view::remove(t);
    } catch (...) {  // nothing to report from a destructor
    }
}

ScratchModel::~ScratchModel() {
  try {
    gmsh::model::setCurrent(name_);
    gmsh::model::remove();
    gmsh::model::setCurrent(previous_);
  } catch (...) {  // nothing sensible to report from a destructor
  }
}

}  // namespace aniquad::gmsh_detail
