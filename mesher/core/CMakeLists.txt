# Eigen only: builds and tests without Gmsh, MPI or HDF5.
file(GLOB core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
aniquad_library(NAME core SOURCES ${core_sources} DEPS Eigen3::Eigen)
