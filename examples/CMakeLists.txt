# The numbered examples: every examples/NN_name.cpp is an executable linking aniquad::fe and a
# CTest smoke test run with --small (a new numbered file is picked up without editing this).
# The sanitizer build runs about 35x slower: its smoke tests get the suite's timeout.
set(example_timeout 120)
if(ANIQUAD_SANITIZE)
  set(example_timeout 1800)
endif()
file(GLOB example_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
foreach(src ${example_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_${name} ${src})
  set_target_properties(example_${name} PROPERTIES OUTPUT_NAME ${name})
  target_link_libraries(example_${name} PRIVATE aniquad::fe MPI::MPI_CXX)  # they write files (io/write_h5.hpp)
  aniquad_warnings(example_${name})
  add_test(NAME example_${name} COMMAND example_${name} --small --out ${CMAKE_CURRENT_BINARY_DIR}/out_${name}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example_${name} PROPERTIES TIMEOUT ${example_timeout}
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  aniquad_full_stacks(example_${name})
endforeach()

# The MPI batch example is a shell script around the `aniquad` command line.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/06_mpi_batch.sh)
  add_test(NAME example_06_mpi_batch
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/06_mpi_batch.sh --small --out ${CMAKE_CURRENT_BINARY_DIR}/out_06_mpi_batch
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example_06_mpi_batch PROPERTIES TIMEOUT ${example_timeout} PROCESSORS 2
                       ENVIRONMENT "ANIQUAD=$<TARGET_FILE:aniquad>;MPIEXEC=${MPIEXEC_EXECUTABLE};OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  aniquad_full_stacks(example_06_mpi_batch)
endif()

# Python examples (Debian's /usr/bin/python3 with dolfinx / h5py) around the `aniquad` command
# line: example_<test> runs SCRIPT ANIQUAD --small --out out_<test> plus any further arguments.
function(aniquad_python_example test script)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${script})
    return()
  endif()
  add_test(NAME example_${test}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:aniquad> --small
                   --out ${CMAKE_CURRENT_BINARY_DIR}/out_${test} ${ARGN}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example_${test} PROPERTIES TIMEOUT ${example_timeout}
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  aniquad_full_stacks(example_${test})
endfunction()

# The adaptive loop closed with dolfinx: solve, hand the solution to `aniquad adapt` in the .h5,
# next mesh, repeat; on the square, and on a curved CAD surface (Laplace-Beltrami on the quarter
# cylinder, second-order quads).
aniquad_python_example(07_dolfinx_loop 07_dolfinx_loop.py)
aniquad_python_example(07_dolfinx_loop_cylinder 07_dolfinx_loop.py --surface cylinder)
# --complexity N asks for N quads: the quads obtained on a layer, flat and on a sphere (fails when
# one is more than 10 % off N).
aniquad_python_example(08_complexity 08_complexity.py)
