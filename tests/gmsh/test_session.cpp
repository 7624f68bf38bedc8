#include <gmsh.h>
#include <gtest/gtest.h>

#include "mesher/gmsh/session.hpp"

namespace aniquad {
namespace {

TEST(GmshSession, ReferenceCountedInitialiseAndFinalise) {
  ASSERT_EQ(GmshSession::count(), 0);
  {
    GmshSession outer;
    EXPECT_EQ(GmshSession::count(), 1);
    double terminal = -1;
    gmsh::option::getNumber("General.Terminal", terminal);
    EXPECT_EQ(terminal, 0.0);
    gmsh::model::add("kept_by_outer");
    {
      GmshSession inner;
      EXPECT_EQ(GmshSession::count(), 2);
    }
    // The inner session must not have finalised Gmsh: the model is still there.
    std::vector<std::string> names;
    gmsh::model::list(names);
    EXPECT_NE(std::find(names.begin(), names.end(), "kept_by_outer"), names.end());
  }
  EXPECT_EQ(GmshSession::count(), 0);
  GmshSession again;  // re-initialising after finalize works
  std::vector<std::string> names;
  gmsh::model::list(names);
  EXPECT_EQ(std::find(names.begin(), names.end(), "kept_by_outer"), names.end());
}

}  // namespace
}  // namespace aniquad
