# SPDX-License-Identifier: MIT
find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per module: magex_<module>_tests from tests/<module>/*_test.cpp, for the
# modules of MAGEX_TEST_MODULES less those of MAGEX_SKIP_TEST_MODULES (the sanitizer suite leaves
# out cli: make asan). The target magex_tests builds them all.
# Tests see MAGEX_SHARED_DIR (the shared dataset, may be absent) and MAGEX_CLI (the program).
set(MAGEX_TEST_MODULES core map graph seg sim plan env learn viz exp cli dist)
set(MAGEX_SKIP_TEST_MODULES "" CACHE STRING
    "Modules whose tests are not built (a list, e.g. cli: then the program is not built either)")
get_filename_component(MAGEX_SHARED_DIR_DEFAULT "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)
set(MAGEX_SHARED_DIR "${MAGEX_SHARED_DIR_DEFAULT}" CACHE PATH "Folder holding maps/ and paper/")

# tests/support, compiled once for every test binary. With MAGEX_PCH, the GoogleTest and
# GoogleMock headers are precompiled here once and every test binary reuses them.
add_library(magex_test_support STATIC ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
target_include_directories(magex_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(magex_test_support PUBLIC magex::map GTest::gtest GTest::gmock
                      PRIVATE magex_options)
target_compile_definitions(magex_test_support PUBLIC
  MAGEX_SHARED_DIR="${MAGEX_SHARED_DIR}"
  MAGEX_CLI="$<TARGET_FILE:magex>"
  MAGEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(MAGEX_PCH)
  target_precompile_headers(magex_test_support PRIVATE <gmock/gmock.h> <gtest/gtest.h>)
endif()
add_custom_target(magex_tests)

function(magex_add_tests module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(magex_${module}_tests ${sources})
  set(lib magex::${module})
  if(module STREQUAL "cli")
    set(lib magex::exp)
  endif()
  target_link_libraries(magex_${module}_tests PRIVATE ${lib} magex_test_support
                        GTest::gtest_main magex_options)
  if(MAGEX_PCH)
    target_precompile_headers(magex_${module}_tests REUSE_FROM magex_test_support)
  endif()
  if(module STREQUAL "cli")
    add_dependencies(magex_${module}_tests magex)
  endif()
  add_dependencies(magex_tests magex_${module}_tests)
  gtest_discover_tests(magex_${module}_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
  set_property(GLOBAL APPEND PROPERTY MAGEX_TEST_TARGETS magex_${module}_tests)
endfunction()

foreach(module IN LISTS MAGEX_TEST_MODULES)
  if(NOT module IN_LIST MAGEX_SKIP_TEST_MODULES)
    magex_add_tests(${module})
  endif()
endforeach()

# It runs the magex program, so it is left out with the cli tests (the sanitizer build).
if(NOT "cli" IN_LIST MAGEX_SKIP_TEST_MODULES)
# The full Table I reproduction (tests/identity): every committed sweep rerun, labelled slow.
add_executable(magex_identity_tests ${CMAKE_CURRENT_SOURCE_DIR}/identity/table1_full_test.cpp
               ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
target_include_directories(magex_identity_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(magex_identity_tests PRIVATE magex::map GTest::gtest GTest::gmock
                      GTest::gtest_main magex_options)
target_compile_definitions(magex_identity_tests PRIVATE
  MAGEX_SHARED_DIR="${MAGEX_SHARED_DIR}"
  MAGEX_CLI="$<TARGET_FILE:magex>"
  MAGEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(magex_identity_tests magex)
gtest_discover_tests(magex_identity_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1800)
set_property(GLOBAL APPEND PROPERTY MAGEX_TEST_TARGETS magex_identity_tests)
endif()

# Test labels (STYLE.md section 7, docs/testing.md). Every test has one kind, `unit` or
# `property`, and the name of its module (core, map, ..., cli); the patterns below (CMake
# regular expressions on the test's name, Suite.Test) give the kind and two more labels:
#   property  seeded loops over generated maps or random inputs, checked against a rule or a
#             brute force;
#   mpi       starts magex under mpirun (make asan skips them: Open MPI's own allocations show
#             as LeakSanitizer leaks);
#   slow      takes long in Release or under the sanitizers (ctest's times, docs/testing.md):
#             make test and make asan skip them, make test-slow (and so CI) runs them in the
#             Release build.
# ctest reads tests/magex_test_labels.cmake (from labels.cmake.in) after the discovered tests,
# so the labels follow the names of the tests a binary holds when it is built.
set(MAGEX_PROPERTY_TESTS
  "^PlannerProperties\\."
  "^Hungarian\\.(EqualsBruteForce|NeverWorseThanGreedy)"
  "^RunEpisode\\.EveryEpisodeOn"
  "On(Random|Generated)[A-Za-z]*$"
  "OverManySeeds$")
set(MAGEX_MPI_TESTS
  "^Mpi(Eval|Train)\\.")
set(MAGEX_SLOW_TESTS
  "^Reproduce\\.(QuickRun|TeamRecipe)"
  "^Eval\\.KilledRunResumesToTheSameResults$"
  "^MpiEval\\."
  "^MpiTrain\\.ActorsAndLearner"
  "^TrainCrash\\."
  "^PlannerProperties\\.(LowerBoundHoldsAcross|Finish(GeneratedFloorPlans|FloorPlansSegmented|RandomMaps))"
  "^SharedMaps\\.EveryMapReadsWithoutError$"
  "^Floorplan\\.EveryFreeCellIsConnectedOverManySeeds$"
  "^DistEval\\.SweepRunsAnySubsetOfJobsToTheSameRows$"
  "^Table1Full\\.")
get_property(MAGEX_TEST_TARGETS GLOBAL PROPERTY MAGEX_TEST_TARGETS)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/labels.cmake.in
               ${CMAKE_CURRENT_BINARY_DIR}/magex_test_labels.cmake @ONLY)
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
             ${CMAKE_CURRENT_BINARY_DIR}/magex_test_labels.cmake)

# tests/cli/mpi_test.cpp starts magex under mpirun when magex was built with MPI.
if(TARGET magex_cli_tests AND MAGEX_WITH_MPI)
  target_compile_definitions(magex_cli_tests PRIVATE MAGEX_TEST_MPI=1)
endif()

# The Python module's tests (tests/python, unittest from the standard library; docs/python.md):
# one ctest test per file, labelled unit and python, run by /usr/bin/python3 (the module's
# interpreter) on the module and program of this build. They need the program, so a build
# without the cli tests (make asan) leaves them out.
if(MAGEX_BUILD_PYTHON AND NOT "cli" IN_LIST MAGEX_SKIP_TEST_MODULES)
  add_dependencies(magex_tests magex_python magex)
  foreach(name maps environment errors cli_identity examples)
    add_test(NAME Python.${name}
             COMMAND ${Python3_EXECUTABLE} -m unittest -v test_${name}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(Python.${name} PROPERTIES
      LABELS "unit;python"
      ENVIRONMENT "MAGEX_PYTHON_DIR=${PROJECT_BINARY_DIR}/python;MAGEX_CLI=$<TARGET_FILE:magex>;MAGEX_SHARED_DIR=${MAGEX_SHARED_DIR};OPENBLAS_NUM_THREADS=1;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
