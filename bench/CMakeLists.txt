# SPDX-License-Identifier: MIT
find_package(benchmark REQUIRED)
get_filename_component(MAGEX_SHARED_DIR_DEFAULT "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(magex_${name} ${src})
  target_link_libraries(magex_${name} PRIVATE magex::exp benchmark::benchmark magex_options)
  target_compile_definitions(magex_${name} PRIVATE MAGEX_SHARED_DIR="${MAGEX_SHARED_DIR_DEFAULT}"
                                                   MAGEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
