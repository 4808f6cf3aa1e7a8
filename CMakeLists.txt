# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.20)
project(magex VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MAGEX_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MAGEX_BUILD_BENCH "Build the Google Benchmark binaries" OFF)
option(MAGEX_WERROR "Treat warnings as errors" OFF)
option(MAGEX_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
# Opt-in: -march=native lets Eigen use AVX2/FMA (the network meets its speed targets with it,
# docs/learning.md). Off by default: results then depend on the CPU's instruction set.
option(MAGEX_NATIVE "Optimise for this machine's CPU (-march=native)" OFF)
# Precompiled headers change no generated code, only the time to compile (docs/testing.md).
option(MAGEX_PCH "Precompile GoogleTest and GoogleMock for the tests and CLI11 for the magex program" ON)
# Unity builds (CMake's UNITY_BUILD, batches of 8 files per translation unit) change no results,
# only the time of a build from scratch (docs/testing.md). Off by default for incremental work; `make test` and `make asan` turn it on.
option(MAGEX_UNITY "Compile the libraries and tests as unity builds" OFF)
if(MAGEX_UNITY)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PNG REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(GIF 5 REQUIRED)  # giflib (Debian: libgif-dev), for the animated episode GIF

add_library(magex_options INTERFACE)
target_compile_options(magex_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports false -Wrestrict on std::string concatenation (GCC bug 105329).
  target_compile_options(magex_options INTERFACE -Wno-restrict)
endif()
if(MAGEX_WERROR)
  target_compile_options(magex_options INTERFACE -Werror)
endif()
if(MAGEX_NATIVE)
  target_compile_options(magex_options INTERFACE -march=native)
endif()
if(MAGEX_SANITIZE)
  target_compile_options(magex_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                 -fno-sanitize-recover=undefined)
  target_link_options(magex_options INTERFACE -fsanitize=address,undefined)
endif()

# magex_add_module(NAME DEPS ...): library magex_NAME (alias magex::NAME) from src/NAME/*.cpp,
# public headers under include/magex/NAME/. Modules may depend only on those listed in STYLE.md.
function(magex_add_module name)
  cmake_parse_arguments(ARG "" "" "DEPS;EXTERNAL" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  if(NOT sources)  # a module whose sources are still to come: headers only
    add_library(magex_${name} INTERFACE)
    add_library(magex::${name} ALIAS magex_${name})
    target_include_directories(magex_${name} INTERFACE ${PROJECT_SOURCE_DIR}/include)
    target_link_libraries(magex_${name} INTERFACE ${ARG_DEPS} ${ARG_EXTERNAL})
    return()
  endif()
  add_library(magex_${name} STATIC ${sources})
  add_library(magex::${name} ALIAS magex_${name})
  if(MAGEX_BUILD_PYTHON)
    # -fno-semantic-interposition: the compiler may still inline and call directly within a
    # library, as without PIC (nothing interposes magex's functions).
    set_target_properties(magex_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(magex_${name} PRIVATE -fno-semantic-interposition)
  endif()
  target_include_directories(magex_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include
                                           PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(magex_${name} PUBLIC ${ARG_DEPS} ${ARG_EXTERNAL} PRIVATE magex_options)
endfunction()

# The Python module (python/, docs/python.md): pybind11 over Debian's /usr/bin/python3 (the
# interpreter that sees python3-numpy and python3-torch), on by default when both are found. The
# libraries are linked into a shared module, so they (not the programs) are compiled position
# independent then.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 QUIET COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
# Not under the sanitizers or the fuzzer: an instrumented module cannot load into the plain
# interpreter.
if(Python3_FOUND AND pybind11_FOUND AND NOT MAGEX_SANITIZE AND NOT MAGEX_BUILD_FUZZ)
  set(MAGEX_BUILD_PYTHON_DEFAULT ON)
else()
  set(MAGEX_BUILD_PYTHON_DEFAULT OFF)
endif()
option(MAGEX_BUILD_PYTHON "Build the Python module (pybind11, python3-dev, python3-numpy)"
       ${MAGEX_BUILD_PYTHON_DEFAULT})
if(MAGEX_BUILD_PYTHON AND NOT (Python3_FOUND AND pybind11_FOUND))
  message(FATAL_ERROR "MAGEX_BUILD_PYTHON=ON but pybind11 or Python 3 with NumPy was not found; "
                      "install pybind11-dev python3-dev python3-numpy (scripts/setup.sh does) "
                      "or configure with -DMAGEX_BUILD_PYTHON=OFF")
endif()
message(STATUS "magex: Python module ${MAGEX_BUILD_PYTHON} (${Python3_EXECUTABLE})")

magex_add_module(core EXTERNAL Threads::Threads)
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE MAGEX_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT MAGEX_GIT_COMMIT)
  set(MAGEX_GIT_COMMIT unknown)
endif()
target_compile_definitions(magex_core PRIVATE MAGEX_VERSION="${PROJECT_VERSION}"
                           MAGEX_GIT_COMMIT="${MAGEX_GIT_COMMIT}"
                           MAGEX_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
magex_add_module(map DEPS magex::core EXTERNAL PNG::PNG yaml-cpp)
magex_add_module(graph DEPS magex::core EXTERNAL Eigen3::Eigen)
magex_add_module(sim DEPS magex::core magex::map)
magex_add_module(seg DEPS magex::core magex::map magex::graph EXTERNAL nlohmann_json::nlohmann_json)
magex_add_module(viz DEPS magex::core magex::map magex::graph magex::seg magex::sim
                 EXTERNAL PkgConfig::CAIRO GIF::GIF)
magex_add_module(plan DEPS magex::core magex::map magex::graph magex::seg magex::sim)
magex_add_module(env DEPS magex::core magex::map magex::graph magex::seg magex::sim magex::plan)
magex_add_module(learn DEPS magex::core magex::graph magex::seg magex::sim magex::plan magex::env
                 EXTERNAL Eigen3::Eigen nlohmann_json::nlohmann_json)
# The product model (models/magdqn.json) is looked up in the source tree too (learn/product_model).
target_compile_definitions(magex_learn PRIVATE MAGEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
magex_add_module(exp DEPS magex::core magex::map magex::graph magex::seg magex::sim magex::plan
                 magex::learn magex::viz EXTERNAL nlohmann_json::nlohmann_json)

# MPI (docs/distributed.md): optional, on by default when an MPI (Debian: libopenmpi-dev) is
# found. mpi.h is included by src/dist/communicator.cpp only; without MPI, magex::dist is a stub
# (one rank) and magex builds and runs as before.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  set(MAGEX_WITH_MPI_DEFAULT ON)
else()
  set(MAGEX_WITH_MPI_DEFAULT OFF)
endif()
option(MAGEX_WITH_MPI "Build magex::dist with MPI (eval and train over mpirun ranks)"
       ${MAGEX_WITH_MPI_DEFAULT})
if(MAGEX_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "MAGEX_WITH_MPI=ON but no MPI was found; install libopenmpi-dev "
                      "(scripts/setup.sh does) or configure with -DMAGEX_WITH_MPI=OFF")
endif()
magex_add_module(dist DEPS magex::exp magex::learn)
if(MAGEX_WITH_MPI)
  target_link_libraries(magex_dist PRIVATE MPI::MPI_CXX)
  target_compile_definitions(magex_dist PRIVATE MAGEX_HAVE_MPI=1)
endif()
message(STATUS "magex: MPI ${MAGEX_WITH_MPI}")

file(GLOB cli_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/cli/*.cpp)
add_executable(magex ${cli_sources})
# Each command file keeps its options struct, run() and registrar in an anonymous namespace
# under the same names, so the program is never a unity build; its precompiled header serves it.
set_target_properties(magex PROPERTIES UNITY_BUILD OFF)
target_link_libraries(magex PRIVATE magex::exp magex::dist CLI11::CLI11 magex_options)
# configs/splits.json (train refuses test-split maps) is looked up in the source tree too.
target_compile_definitions(magex PRIVATE MAGEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The CLI's files all parse CLI11, nlohmann/json, Eigen and the library headers of commands.hpp:
# parse them once for every apps/cli file (docs/cli.md gives the measured CPU times).
if(MAGEX_PCH)
  target_precompile_headers(magex PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <Eigen/Core>
                            ${PROJECT_SOURCE_DIR}/apps/cli/commands.hpp)
endif()

install(TARGETS magex RUNTIME DESTINATION bin)
install(FILES models/magdqn.json DESTINATION share/magex/models)
install(FILES configs/splits.json DESTINATION share/magex/configs)

if(MAGEX_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(MAGEX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MAGEX_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# libFuzzer targets (fuzz/, docs/testing.md): clang only; every magex library is built with the
# fuzzer's coverage instrumentation plus address and undefined-behaviour sanitizers.
option(MAGEX_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
if(MAGEX_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MAGEX_BUILD_FUZZ=ON needs clang (libFuzzer), found "
                        "${CMAKE_CXX_COMPILER_ID}; configure a fresh build folder with "
                        "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  target_compile_options(magex_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                                                 -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  target_link_options(magex_options INTERFACE -fsanitize=address,undefined)
  add_subdirectory(fuzz)
endif()
