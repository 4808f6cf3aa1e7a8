// SPDX-License-Identifier: MIT
#pragma once

#include <sstream>
#include <string>

namespace magex::detail {
[[noreturn]] void check_failed(const char* file, int line, const char* condition,
                               const std::string& detail);
}  // namespace magex::detail

/// Aborts with file, line and the failed condition when a programmer's invariant is broken.
/// Always on. Never use it for user input: throw a `magex::Error` subclass instead.
#define MAGEX_CHECK(cond)                                                \
  do {                                                                   \
    if (!(cond)) ::magex::detail::check_failed(__FILE__, __LINE__, #cond, ""); \
  } while (false)

/// Like MAGEX_CHECK for a binary comparison, printing both values.
#define MAGEX_CHECK_OP(a, op, b)                                                    \
  do {                                                                              \
    const auto& magex_a_ = (a);                                                     \
    const auto& magex_b_ = (b);                                                     \
    if (!(magex_a_ op magex_b_)) {                                                  \
      std::ostringstream magex_os_;                                                 \
      magex_os_ << magex_a_ << " vs " << magex_b_;                                  \
      ::magex::detail::check_failed(__FILE__, __LINE__, #a " " #op " " #b, magex_os_.str()); \
    }                                                                               \
  } while (false)

#define MAGEX_CHECK_EQ(a, b) MAGEX_CHECK_OP(a, ==, b)
#define MAGEX_CHECK_LT(a, b) MAGEX_CHECK_OP(a, <, b)
#define MAGEX_CHECK_LE(a, b) MAGEX_CHECK_OP(a, <=, b)

#ifdef NDEBUG
#define MAGEX_DCHECK(cond) \
  do {                     \
  } while (false)
#else
#define MAGEX_DCHECK(cond) MAGEX_CHECK(cond)
#endif
