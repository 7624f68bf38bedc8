#include "mesher/gmsh/load_geometry.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "mesher/core/input_file.hpp"
#include "mesher/gmsh/detail.hpp"
#include "mesher/gmsh/geo_guard.hpp"
#include "mesher/gmsh/gmsh_model.hpp"

namespace aniquad {
namespace {

/// Gmsh's OpenCASCADE healing options on (when `on`) for the object's lifetime; they are
/// Gmsh-global, so the previous values come back afterwards.
class HealingOptions {
 public:
  explicit HealingOptions(bool on) : on_(on) {
    if (!on_) return;
    for (int i = 0; i < kN; ++i) {
      gmsh::option::getNumber(kNames[i], saved_[i]);
      gmsh::option::setNumber(kNames[i], 1);
    }
  }
  ~HealingOptions() {
    if (!on_) return;
    try {
      for (int i = 0; i < kN; ++i) gmsh::option::setNumber(kNames[i], saved_[i]);
    } catch (...) {  // nothing sensible to report from a destructor
    }
  }
  HealingOptions(const HealingOptions&) = delete;
  HealingOptions& operator=(const HealingOptions&) = delete;

 private:
  static constexpr int kN = 3;
  static constexpr const char* kNames[kN] = {"Geometry.OCCSewFaces", "Geometry.OCCFixDegenerated",
                                             "Geometry.OCCFixSmallEdges"};
  bool on_;
  double saved_[kN] = {};
};

/// Standard output sent to /dev/null for the object's lifetime: OpenCASCADE's IGES reader
/// prints its entity count there itself ("Total number of loaded entities 2932."), past Gmsh's
/// General.Terminal option, into the tables and JSON that aniquad prints.
class QuietStdout {
 public:
  QuietStdout() {
    std::cout.flush();
    std::fflush(stdout);
    saved_ = ::dup(1);
    const int null = ::open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null >= 0) ::dup2(null, 1);
    if (null >= 0) ::close(null);
  }
  ~QuietStdout() {
    std::cout.flush();
    std::fflush(stdout);
    if (saved_ >= 0) {
      ::dup2(saved_, 1);
      ::close(saved_);
    }
  }
  QuietStdout(const QuietStdout&) = delete;
  QuietStdout& operator=(const QuietStdout&) = delete;

 private:
  int saved_ = -1;
};

}  // namespace

CadModel load_geometry(const std::string& path, bool trust_geo) {
  namespace fs = std::filesystem;
  const std::string unreadable = unreadable_reason(path);
  if (fs::is_directory(path)) throw GmshError(path + ": " + unreadable);
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  static const char* const kExtensions[] = {".step", ".stp", ".brep", ".iges", ".igs", ".geo"};
  if (std::find(std::begin(kExtensions), std::end(kExtensions), ext) == std::end(kExtensions))
    throw GmshError(path + ": unsupported geometry format '" + ext +
                    "' (expected .step, .stp, .brep, .iges, .igs or .geo)");
  if (!unreadable.empty()) throw GmshError(path + ": " + unreadable);
  if (ext == ".geo" && !trust_geo) check_geo_commands(path);
  // IGES carries faces without their shared topology, and its curves meet within the file's
  // tolerance only: OpenCASCADE sews the faces and repairs degenerate and tiny edges on
  // import (OCC's sample hammer.iges left a surface whose boundary did not close in (u,v)
  // without it, and meshes with it). Not for BREP/STEP, which carry their topology: healing
  // made OCC's sample BREP files worse (Motor-c, Pump_Nut, Top, fuse then failed to close);
  // such a file is read again with it only where OpenCASCADE fails on it as it is (OCC's
  // Axis_of_bearing.brep: Standard_ConstructionError in Gmsh's OCCRegion::bounds; sewn, its
  // 63 faces load).
  const bool iges = ext == ".iges" || ext == ".igs";
  auto read = [&](bool heal) {
    auto model = std::make_shared<gmsh_detail::ModelHandle>(path);
    // merge (not open) loads into the fresh current model and throws on failure.
    gmsh_detail::guarded(path + ": reading", [&] {
      model->make_current();
      const HealingOptions healing(heal);
      const std::unique_ptr<QuietStdout> quiet = iges ? std::make_unique<QuietStdout>() : nullptr;
      gmsh::merge(path);
      if (ext == ".geo") gmsh::model::geo::synchronize();
    });
    return model;
  };
  std::shared_ptr<gmsh_detail::ModelHandle> model;
  std::string note;
  try {
    model = read(iges);
  } catch (const GmshError& e) {
    if (iges || ext == ".geo") throw;
    try {
      model = read(true);
    } catch (const GmshError&) {
      throw GmshError(std::string(e.what()) + "; also with OpenCASCADE's sewing and repair");
    }
    std::string why = e.what();
    if (const std::string prefix = path + ": reading: "; why.rfind(prefix, 0) == 0)
      why.erase(0, prefix.size());
    note = path +
           ": read with OpenCASCADE's faces sewn and small and degenerate edges repaired (as it is: " + why +
           ")";
  }
  CadModel out = gmsh_detail::extract_model(model);
  if (!note.empty()) out.notes.push_back(note);
  return out;
}

}  // namespace aniquad
