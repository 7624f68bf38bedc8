add_subdirectory(solver)  # the small reference FE solver (Q1 / P1) used by the adaptive loop

# The public C++ API and the pipeline: everything the command line does, as library calls.
# Its rooms, each with one job (README "Architecture"; a room includes only the rooms before
# it): api (the public headers), chart (plain meshes on their CAD surface or a plane),
# quality (measures on the surface), driver (the pipeline over a Team, MPI, staged writing),
# convert (given triangles), transfer (prior solutions and their fields), metric (a job's
# model and metric), adaptive (the adaptive loop).
set(fe_rooms api chart quality driver convert transfer metric adaptive)
set(fe_sources)
foreach(room ${fe_rooms})
  file(GLOB room_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/*.cpp)
  list(APPEND fe_sources ${room_sources})
endforeach()
aniquad_library(NAME fe SOURCES ${fe_sources}
  DEPS aniquad::core aniquad::background aniquad::smt aniquad::cases aniquad::gmsh aniquad::adapt
       aniquad::io aniquad::fe_solver
  PRIVATE_DEPS MPI::MPI_CXX fmt::fmt)  # MPI private: api.hpp's users compile without its flags

# Process-wide settings of the programs (allocator): the driver's, no library calls them.
aniquad_library(NAME process SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/process/process.cpp DEPS aniquad::core)

# The benchmarks behind `aniquad bench`: only the command line links them (not API users).
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
add_library(aniquad_bench STATIC ${bench_sources})
target_link_libraries(aniquad_bench PUBLIC aniquad::fe MPI::MPI_CXX nlohmann_json::nlohmann_json PRIVATE fmt::fmt)
aniquad_warnings(aniquad_bench)

# The `aniquad` command line (CLI11 kept in its own translation units): a library the
# executable and the in-process tests both link.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
list(REMOVE_ITEM cli_sources ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
add_library(aniquad_cli STATIC ${cli_sources})
target_link_libraries(aniquad_cli PUBLIC aniquad::fe aniquad_bench aniquad::process MPI::MPI_CXX CLI11::CLI11 PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
aniquad_warnings(aniquad_cli)
add_executable(aniquad cli/main.cpp)
target_link_libraries(aniquad PRIVATE aniquad_cli)
aniquad_warnings(aniquad)
install(TARGETS aniquad RUNTIME DESTINATION bin)
