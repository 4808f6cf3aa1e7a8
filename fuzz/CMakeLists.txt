# SPDX-License-Identifier: MIT
# libFuzzer targets, one per reader of user files (docs/testing.md). Configured only with
# MAGEX_BUILD_FUZZ=ON and clang; the libraries are instrumented through magex_options.

# magex_add_fuzzer(NAME LIBS...): executable magex_fuzz_NAME from fuzz_NAME.cpp.
function(magex_add_fuzzer name)
  add_executable(magex_fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  target_include_directories(magex_fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                             ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(magex_fuzz_${name} PRIVATE ${ARGN} magex_options)
  target_compile_options(magex_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(magex_fuzz_${name} PRIVATE -fsanitize=fuzzer)
endfunction()

find_package(ZLIB REQUIRED)
magex_add_fuzzer(png magex::map ZLIB::ZLIB)
magex_add_fuzzer(pgm magex::map)
magex_add_fuzzer(ros_yaml magex::map)
magex_add_fuzzer(graph_json magex::seg)
magex_add_fuzzer(model magex::learn)
magex_add_fuzzer(trials_csv magex::exp)
magex_add_fuzzer(train_csv magex::exp)

# The seed-corpus writer: an ordinary program (magex's writers, libpng via the tests' helper).
add_executable(magex_fuzz_make_corpus ${CMAKE_CURRENT_SOURCE_DIR}/make_corpus.cpp)
target_include_directories(magex_fuzz_make_corpus PRIVATE ${PROJECT_SOURCE_DIR}/tests/map)
target_link_libraries(magex_fuzz_make_corpus PRIVATE magex::exp magex::learn magex::seg
                      magex::map PNG::PNG magex_options)
