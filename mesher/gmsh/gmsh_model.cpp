#include "mesher/gmsh/gmsh_model.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "mesher/gmsh/detail.hpp"

namespace aniquad::gmsh_detail {

ModelHandle::ModelHandle(std::string source) : source_(std::move(source)) {
  guarded(source_ + ": creating a Gmsh model", [&] {
    std::vector<std::string> names;
    gmsh::model::list(names);
    for (int i = 0;; ++i) {
      name_ = "aniquad_model_" + std::to_string(i);
      if (std::find(names.begin(), names.end(), name_) == names.end()) break;
    }
    gmsh::model::add(name_);
  });
}

ModelHandle::~ModelHandle() {
  try {
    std::string current;
    gmsh::model::getCurrent(current);
    gmsh::model::setCurrent(name_);
    gmsh::model::remove();
    if (current != name_) gmsh::model::setCurrent(current);
  } catch (...) {  // nothing sensible to report from a destructor
  }
}

void ModelHandle::make_current() const {
  // setCurrent searches the model list by name and resets every model's visibility; it is
  // skipped when this model is current already (the smoothers evaluate one point per call:
  // setCurrent took 1.6 % of a conversion's instructions, getCurrent takes a third of that).
  guarded_lazy([&] { return source_ + ": selecting Gmsh model " + name_; },
               [&] {
                 thread_local std::string current;
                 gmsh::model::getCurrent(current);
                 if (current != name_) gmsh::model::setCurrent(name_);
               });
}

}  // namespace aniquad::gmsh_detail
