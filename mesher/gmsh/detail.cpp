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

/// Curve and surface names (STEP labels, setEntityName), solid names with their bounding
/// surfaces, and the physical groups of dimension 1 and 2 (.geo, .msh), in Gmsh's order.
std::vector<ModelName> read_names(const std::string& src) {
  std::vector<ModelName> out;
  guarded(src + ": names", [&] {
    for (int dim = 1; dim <= 2; ++dim) {
      gmsh::vectorpair ents;
      gmsh::model::getEntities(ents, dim);
      for (const auto& [d, tag] : ents) {
        std::string name;
        gmsh::model::getEntityName(d, tag, name);
        if (!name.empty()) out.push_back({d, tag, false, name, {tag}});
      }
    }
    // A solid's own name (a STEP part's label) goes with the surfaces that bound it.
    gmsh::vectorpair solids;
    gmsh::model::getEntities(solids, 3);
    for (const auto& [d, tag] : solids) {
      std::string name;
      gmsh::model::getEntityName(d, tag, name);
      if (name.empty()) continue;
      gmsh::vectorpair faces;
      gmsh::model::getBoundary({{d, tag}}, faces, false, false, false);
      ModelName n{d, tag, false, name, {}};
      for (const auto& f : faces) n.entities.push_back(std::abs(f.second));
      std::sort(n.entities.begin(), n.entities.end());
      n.entities.erase(std::unique(n.entities.begin(), n.entities.end()), n.entities.end());
      out.push_back(std::move(n));
    }
    gmsh::vectorpair groups;
    gmsh::model::getPhysicalGroups(groups);
    for (const auto& [d, tag] : groups) {
      if (d != 1 && d != 2) continue;
      ModelName n{d, tag, true, {}, {}};
      gmsh::model::getPhysicalName(d, tag, n.name);
      gmsh::model::getEntitiesForPhysicalGroup(d, tag, n.entities);
      std::sort(n.entities.begin(), n.entities.end());
      out.push_back(std::move(n));
    }
  });
  return out;
}

}  // namespace aniquad::gmsh_detail
