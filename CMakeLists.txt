cmake_minimum_required(VERSION 3.25)
project(aniquad VERSION 0.1.0 LANGUAGES C CXX)  # C: FindHDF5 COMPONENTS C, MPI::MPI_C

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ANIQUAD_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(ANIQUAD_BUILD_TESTS "Build the test suite" ON)
option(ANIQUAD_PARANOID "Validate the whole mesh after every local operation" OFF)

include(cmake/aniquad_deps.cmake)
include(cmake/aniquad_target.cmake)

add_subdirectory(mesher)
add_subdirectory(adapt)
add_subdirectory(io)
add_subdirectory(fe_bridge)
if(ANIQUAD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(examples)
endif()

include(cmake/aniquad_install.cmake)
