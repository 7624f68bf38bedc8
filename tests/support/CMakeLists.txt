# Shared fixtures: tiny named meshes, analytic patches, random generators.
file(GLOB support_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(aniquad_test_support STATIC ${support_sources})
target_include_directories(aniquad_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aniquad_test_support PUBLIC aniquad::core GTest::gtest)
aniquad_warnings(aniquad_test_support)
