// SPDX-License-Identifier: MIT
#pragma once

#include <string>

namespace magex {

/// The magex version string (from CMake's project version).
std::string version();

/// A short description of the host: name, cores, CPU model when known.
std::string host_description();

}  // namespace magex
