# Tests of the public API, the `aniquad` command line (in process and as a subprocess), MPI
# runs and the installed CMake package.
add_subdirectory(solver)  # the reference FE solver's tests
file(GLOB fe_bridge_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM fe_bridge_test_sources ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi_errors.cpp   # the MPI executable
                                        ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi_dealing.cpp  # (the same)
                                        ${CMAKE_CURRENT_SOURCE_DIR}/test_process.cpp)     # process_tests
aniquad_test(NAME fe_bridge_tests FULL_STACKS SOURCES ${fe_bridge_test_sources} mpi_environment.cpp
  DEPS aniquad_cli aniquad::fe aniquad::fe_solver aniquad::io fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(fe_bridge_tests PRIVATE ANIQUAD_EXE="$<TARGET_FILE:aniquad>")
add_dependencies(fe_bridge_tests aniquad)

# The programs' process settings (fe_bridge/process).
aniquad_test(NAME process_tests SOURCES test_process.cpp DEPS aniquad::process aniquad::core)

# An error on one rank only: every rank stops with the same code and message, none hangs; the
# work items dealt by tickets.
add_executable(fe_mpi_errors test_mpi_errors.cpp test_mpi_dealing.cpp)
target_link_libraries(fe_mpi_errors PRIVATE aniquad_cli GTest::gtest MPI::MPI_CXX)
aniquad_warnings(fe_mpi_errors)
add_test(NAME fe_mpi_errors_np2 COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe
         ${MPIEXEC_PREFLAGS} $<TARGET_FILE:fe_mpi_errors> ${MPIEXEC_POSTFLAGS})
set_tests_properties(fe_mpi_errors_np2 PROPERTIES PROCESSORS 2 TIMEOUT 120
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
aniquad_full_stacks(fe_mpi_errors_np2)

# Seeded mutations of valid .msh / .h5 / .xdmf inputs through convert, adapt, mesh
# --metric-from and quality: no crash, no hang over 10 s, no exit 3 (the full pass is
# `fuzz_cli.py EXE DIR --count 1000` in the sanitizer build, README "Hardening").
add_test(NAME fe_fuzz_inputs_fast
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_cli.py $<TARGET_FILE:aniquad>
          ${CMAKE_CURRENT_BINARY_DIR}/fuzz_fast --count 72 --seed 7 --jobs 2)
set_tests_properties(fe_fuzz_inputs_fast PROPERTIES PROCESSORS 2 TIMEOUT 600)
aniquad_full_stacks(fe_fuzz_inputs_fast)

# P = 1, 2, 4 give identical files; an error under MPI is reported once and nobody hangs.
add_test(NAME fe_mpi_identical_np124
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_identical.sh $<TARGET_FILE:aniquad> ${MPIEXEC_EXECUTABLE}
          ${CMAKE_CURRENT_BINARY_DIR}/mpi_identical)
set_tests_properties(fe_mpi_identical_np124 PROPERTIES PROCESSORS 2 TIMEOUT 400 PASS_REGULAR_EXPRESSION "PASS")

# find_package(aniquad) from an outside project, against `cmake --install` of this tree
# (needs the whole project built, as `cmake --install` does).
add_test(NAME fe_install_consumer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/consumer
          ${CMAKE_CURRENT_BINARY_DIR}/consumer_work ${CMAKE_COMMAND})
set_tests_properties(fe_install_consumer PROPERTIES TIMEOUT 900 PASS_REGULAR_EXPRESSION "PASS" RUN_SERIAL TRUE)
aniquad_full_stacks(fe_mpi_identical_np124 fe_install_consumer)

# A real FE client: dolfinx 0.5 (Debian's python3-dolfinx) reads the files of closed-surface
# families and OpenCASCADE sample CAD files and integrates their area.
add_test(NAME fe_dolfinx_reads_surfaces
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dolfinx_area.py $<TARGET_FILE:aniquad>
          ${CMAKE_CURRENT_BINARY_DIR}/dolfinx_area)
set_tests_properties(fe_dolfinx_reads_surfaces PROPERTIES TIMEOUT 600 PASS_REGULAR_EXPRESSION "PASS"
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
aniquad_full_stacks(fe_dolfinx_reads_surfaces)

# Second-order quads: dolfinx reads degree-2 geometry, areas within 1e-5, Jacobians positive at
# the Gauss points against the exact normals.
add_test(NAME fe_dolfinx_order2
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dolfinx_order2.py $<TARGET_FILE:aniquad>
          ${CMAKE_CURRENT_BINARY_DIR}/dolfinx_order2)
set_tests_properties(fe_dolfinx_order2 PROPERTIES TIMEOUT 600 PASS_REGULAR_EXPRESSION "PASS"
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# dolfinx applies conditions by the output's tags: Dirichlet on a CAD curve and on a physical
# curve, a coefficient on a physical surface, exact solution; the .msh's groups via meshio.
add_test(NAME fe_dolfinx_tags
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dolfinx_tags.py $<TARGET_FILE:aniquad>
          ${CMAKE_CURRENT_BINARY_DIR}/dolfinx_tags)
set_tests_properties(fe_dolfinx_tags PROPERTIES TIMEOUT 600 PASS_REGULAR_EXPRESSION "PASS"
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# Real runs in paranoid mode (ANIQUAD_PARANOID=1: the whole mesh validated after every mesh
# operation): the paper's plate, and a CAD file whose thin faces take the cavity repair.
add_test(NAME cli_paranoid_runs
         COMMAND sh -c "$<TARGET_FILE:aniquad> -q mesh --case plate -o plate.h5 && $<TARGET_FILE:aniquad> -q mesh /usr/share/opencascade/data/occ/Pump_Nut.brep --metric-iso 1.07675 -o nut.h5"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli_paranoid_runs PROPERTIES ENVIRONMENT "ANIQUAD_PARANOID=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1" TIMEOUT 120)
