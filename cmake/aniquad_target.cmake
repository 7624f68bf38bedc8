# aniquad_library(NAME name SOURCES ... DEPS ...): a static library aniquad_<name>
# with alias aniquad::<name>, includes rooted at the repository top, warnings on.
function(aniquad_warnings tgt)
  target_compile_options(${tgt} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                        -Wold-style-cast -Wcast-align -Woverloaded-virtual)
  if(ANIQUAD_SANITIZE)
    target_compile_options(${tgt} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                          -fno-sanitize-recover=undefined)
    target_link_options(${tgt} PUBLIC -fsanitize=address,undefined)
  endif()
  if(ANIQUAD_PARANOID)
    target_compile_definitions(${tgt} PRIVATE ANIQUAD_PARANOID=1)
  endif()
endfunction()

function(aniquad_library)
  cmake_parse_arguments(A "" "NAME" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(aniquad_${A_NAME} STATIC ${A_SOURCES})
  add_library(aniquad::${A_NAME} ALIAS aniquad_${A_NAME})
  set_target_properties(aniquad_${A_NAME} PROPERTIES EXPORT_NAME ${A_NAME} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(aniquad_${A_NAME} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                      $<INSTALL_INTERFACE:include/aniquad>)
  target_link_libraries(aniquad_${A_NAME} PUBLIC ${A_DEPS} PRIVATE ${A_PRIVATE_DEPS})
  aniquad_warnings(aniquad_${A_NAME})
  set_property(GLOBAL APPEND PROPERTY ANIQUAD_LIBRARIES aniquad_${A_NAME})
endfunction()

# aniquad_test(NAME name SOURCES ... DEPS ...): a GoogleTest executable, each TEST its own ctest entry.
# Under the sanitizer, a test whose process starts MPI or cairo's fonts needs full stacks
# (fast unwinding stops inside those libraries, and OpenMPI's plugins are unloaded before
# LeakSanitizer looks) for cmake/lsan.supp to recognise their process-lifetime allocations.
set(ANIQUAD_FULL_STACKS_ENV "ASAN_OPTIONS=detect_leaks=1:fast_unwind_on_malloc=0")
function(aniquad_full_stacks)
  if(ANIQUAD_SANITIZE)
    foreach(t ${ARGN})
      set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT ${ANIQUAD_FULL_STACKS_ENV})
    endforeach()
  endif()
endfunction()

function(aniquad_test)
  cmake_parse_arguments(A "FULL_STACKS" "NAME" "SOURCES;DEPS" ${ARGN})
  add_executable(${A_NAME} ${A_SOURCES})
  target_link_libraries(${A_NAME} PRIVATE ${A_DEPS} aniquad_test_support GTest::gtest_main)
  aniquad_warnings(${A_NAME})
  # gtest_discover_tests splits a ';' list here into separate property arguments, so one
  # variable only: the OpenMPI root switches come from the environment (quickstart.sh
  # exports them), the sanitizer's full stacks from here.
  set(env "OMPI_ALLOW_RUN_AS_ROOT=1")
  if(ANIQUAD_SANITIZE AND A_FULL_STACKS)
    set(env ${ANIQUAD_FULL_STACKS_ENV})
  endif()
  gtest_discover_tests(${A_NAME} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       PROPERTIES ENVIRONMENT "${env}"
                       DISCOVERY_TIMEOUT 60)
endfunction()
