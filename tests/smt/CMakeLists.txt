file(GLOB smt_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
aniquad_test(NAME smt_tests SOURCES ${smt_test_sources}
  DEPS aniquad::smt aniquad::background aniquad::cases aniquad_test_support_gmsh)
add_executable(smt_bench smt_bench.cpp)
target_link_libraries(smt_bench PRIVATE aniquad::smt aniquad_test_support_gmsh aniquad_bench)
aniquad_warnings(smt_bench)
add_executable(smt_cases smt_cases.cpp)
target_link_libraries(smt_cases PRIVATE aniquad::smt aniquad::background aniquad::cases)
aniquad_warnings(smt_cases)

# The reference cases with every operation of the SMT and the post-processing followed by a
# validation of the whole mesh (mesher/core/ops.hpp's paranoid mode): a broken invariant
# throws, naming the operation.
add_test(NAME smt_cases_paranoid COMMAND smt_cases --paranoid --digest)

# The random family against Gmsh's all-quad pipelines (smt_bench --gmsh, README): 20 cases,
# every aniquad mesh all-quad and uninverted (the exit code), the comparison rows printed.
add_test(NAME smt_bench_gmsh_rows
         COMMAND sh -c "set -e; out=$($<TARGET_FILE:smt_bench> 20 0 --gmsh); echo \"$out\"; echo \"$out\" | grep -Eq 'Gmsh Blossom \\+ subdivision \\(alg 3\\) +20 '")
