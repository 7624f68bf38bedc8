#include "mesher/gmsh/load_geometry.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <memory>

#include "mesher/gmsh/detail.hpp"
#include "mesher/gmsh/gmsh_model.hpp"

namespace aniquad {

CadModel load_geometry(const std::string& path) {
  namespace fs = std::filesystem;
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  static const char* const kExtensions[] = {".step", ".stp", ".brep", ".iges", ".igs", ".geo"};
  if (std::find(std::begin(kExtensions), std::end(kExtensions), ext) == std::end(kExtensions))
    throw GmshError(path + ": unsupported geometry format '" + ext +
                    "' (expected .step, .stp, .brep, .iges, .igs or .geo)");
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw GmshError(path + ": no such file");
  auto model = std::make_shared<gmsh_detail::ModelHandle>(path);
  // merge (not open) loads into the fresh current model and throws on failure.
  gmsh_detail::guarded(path + ": reading", [&] {
    model->make_current();
    gmsh::merge(path);
    if (ext == ".geo") gmsh::model::geo::synchronize();
  });
  return gmsh_detail::extract_model(model);
}

}  // namespace aniquad
