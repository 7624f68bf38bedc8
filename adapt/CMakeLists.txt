# adapt/: error estimators and metric construction from a prior FE solution (Eigen, nanoflann).
file(GLOB adapt_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
aniquad_library(NAME adapt SOURCES ${adapt_sources} DEPS aniquad::core Eigen3::Eigen PRIVATE_DEPS nanoflann::nanoflann)
