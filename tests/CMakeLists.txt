# SPDX-License-Identifier: MIT
find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per module: magex_<module>_tests from tests/<module>/*_test.cpp.
# Tests see MAGEX_SHARED_DIR (the shared dataset, may be absent) and MAGEX_CLI (the program).
get_filename_component(MAGEX_SHARED_DIR_DEFAULT "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)
set(MAGEX_SHARED_DIR "${MAGEX_SHARED_DIR_DEFAULT}" CACHE PATH "Folder holding maps/ and paper/")

function(magex_add_tests module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(magex_${module}_tests ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
  target_include_directories(magex_${module}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  set(lib magex::${module})
  if(module STREQUAL "cli")
    set(lib magex::exp)
  endif()
  target_link_libraries(magex_${module}_tests PRIVATE ${lib} magex::map GTest::gtest GTest::gmock
                        GTest::gtest_main magex_options)
  target_compile_definitions(magex_${module}_tests PRIVATE
    MAGEX_SHARED_DIR="${MAGEX_SHARED_DIR}"
    MAGEX_CLI="$<TARGET_FILE:magex>"
    MAGEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(module STREQUAL "cli")
    add_dependencies(magex_${module}_tests magex)
  endif()
  gtest_discover_tests(magex_${module}_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "unit" ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
endfunction()

foreach(module core map graph seg sim plan env learn viz exp cli dist)
  magex_add_tests(${module})
endforeach()

# tests/cli/mpi_test.cpp starts magex under mpirun when magex was built with MPI.
if(TARGET magex_cli_tests AND MAGEX_WITH_MPI)
  target_compile_definitions(magex_cli_tests PRIVATE MAGEX_TEST_MPI=1)
endif()
