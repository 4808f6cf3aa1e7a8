# SPDX-License-Identifier: MIT
# The Python module `magex` (docs/python.md): build/<type>/python/magex.<abi>.so, a thin pybind11
# layer over the libraries. Examples and tests put build/release/python on sys.path when
# `import magex` fails, so they run from the repository root with no environment variables.
# NO_EXTRAS: no link-time optimisation (a long serial link) and no stripping.
pybind11_add_module(magex_python MODULE NO_EXTRAS magex_py.cpp)
set_target_properties(magex_python PROPERTIES OUTPUT_NAME magex
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(magex_python PRIVATE magex::exp magex::env magex::learn
                      Python3::NumPy magex_options)
