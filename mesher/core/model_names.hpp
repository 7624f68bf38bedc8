#pragma once
// Names a CAD model gives its curves and surfaces, carried to the output for the solver:
// an entity's own name (STEP labels, Gmsh's setEntityName; a solid's with the surfaces bounding
// it) or a physical group of a .geo/.msh (its tag, its name and the entities it holds).
#include <map>
#include <string>
#include <vector>

namespace aniquad {

struct ModelName {
  int dim = 2;                ///< 1: curves, 2: surfaces, 3: a solid's name (entities: its surfaces)
  int tag = -1;               ///< the entity's tag, or the physical group's
  bool physical = false;      ///< a physical group (else one entity's own name)
  std::string name;           ///< may be empty for a physical group without a name
  std::vector<int> entities;  ///< a physical group's members, ascending; {tag} for a curve or surface,
                              ///< the bounding surfaces for a solid
};

/// The physical tag of each entity of dimension `dim` that a physical group holds: the lowest
/// such group (the full membership stays in the names table). Entities in no group are absent.
[[nodiscard]] inline std::map<int, int> physical_of(const std::vector<ModelName>& names, int dim) {
  std::map<int, int> out;
  for (const ModelName& n : names)
    if (n.physical && n.dim == dim)
      for (int e : n.entities) {
        auto [it, added] = out.emplace(e, n.tag);
        if (!added && n.tag < it->second) it->second = n.tag;
      }
  return out;
}

/// The own name of entity (dim, tag), "" when it has none.
[[nodiscard]] inline std::string name_of(const std::vector<ModelName>& names, int dim, int tag) {
  for (const ModelName& n : names)
    if (!n.physical && n.dim == dim && n.tag == tag) return n.name;
  return {};
}

/// Whether the table holds a physical group of dimension `dim`.
[[nodiscard]] inline bool has_physical(const std::vector<ModelName>& names, int dim) {
  for (const ModelName& n : names)
    if (n.physical && n.dim == dim) return true;
  return false;
}

}  // namespace aniquad
