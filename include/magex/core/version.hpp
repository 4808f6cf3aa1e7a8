// SPDX-License-Identifier: MIT
#pragma once

#include <string>

namespace magex {

/// The magex version string (from CMake's project version).
std::string version();

/// A short description of the host: name, cores, CPU model when known.
std::string host_description();

}  // namespace magex

namespace magex {
/// The git commit the build was configured from ("unknown" outside a checkout).
std::string git_commit();
/// CMake's build type (Release, Debug, ...).
std::string build_type();
}  // namespace magex
