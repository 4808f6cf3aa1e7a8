// SPDX-License-Identifier: MIT
#include "magex/core/binary_io.hpp"

#include "magex/core/error.hpp"

namespace magex {

void BinaryReader::fail(const std::string& reason) const {
  throw InputError(source_, what_ + ": " + reason);
}

}  // namespace magex
