file(GLOB io_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM io_test_sources ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi.cpp)  # its own MPI executable
aniquad_test(NAME io_tests FULL_STACKS SOURCES ${io_test_sources} io_fixtures.cpp
             DEPS aniquad::io HDF5::HDF5 MPI::MPI_CXX PkgConfig::CAIRO)  # the tests use the writer and HDF5 directly

# Two ranks writing one file collectively; its own main (MPI_Init, RUN_ALL_TESTS, MPI_Allreduce).
add_executable(io_mpi_tests test_mpi.cpp io_fixtures.cpp)
target_link_libraries(io_mpi_tests PRIVATE aniquad::io HDF5::HDF5 aniquad_test_support GTest::gtest MPI::MPI_CXX)
aniquad_warnings(io_mpi_tests)
add_test(NAME io_mpi_np2 COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe
         ${MPIEXEC_PREFLAGS} $<TARGET_FILE:io_mpi_tests> ${MPIEXEC_POSTFLAGS})
set_tests_properties(io_mpi_np2 PROPERTIES PROCESSORS 2
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
aniquad_full_stacks(io_mpi_np2)
