#include "fe_bridge/transfer/solution_source.hpp"

#include <filesystem>
#include <stdexcept>

#include "io/read_mesh.hpp"
#include "mesher/core/input_file.hpp"
#include "mesher/gmsh/msh_io.hpp"
#include "mesher/gmsh/session.hpp"

namespace aniquad {

const NodalField& PriorSolution::field(const std::string& name) const {
  std::string listed;
  for (const NodalField& f : fields) {
    if (f.name == name) return f;
    listed += (listed.empty() ? "" : ", ") + f.name;
  }
  throw std::invalid_argument(path + ": no field '" + name +
                              "' (fields: " + (listed.empty() ? "none" : listed) + ")");
}

PriorSolution read_prior_solution(const std::string& path) {
  if (const std::string why = unreadable_reason(path); !why.empty())
    throw std::invalid_argument(path + ": " + why);
  PriorSolution out;
  out.path = path;
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".msh") {
    GmshSession session;
    MshSolution s = read_msh_solution(path);
    out.mesh = std::move(s.mesh);
    out.fields = std::move(s.fields);
    out.names = std::move(s.names);
  } else if (ext == ".xdmf" || ext == ".h5") {
    io::Solution s = io::read_solution(path);
    out.mesh = std::move(s.mesh);
    out.fields = std::move(s.fields);
  } else {
    throw std::invalid_argument(path + ": unknown solution format '" + ext +
                                "' (expected .msh, .xdmf or .h5)");
  }
  return out;
}

}  // namespace aniquad
