// SPDX-License-Identifier: MIT
#pragma once

#include <stdexcept>
#include <string>

namespace magex {

/// Base of every error magex reports to users. Messages start in lower case, say where, what was
/// found and what was expected, and end without a full stop.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input from a file: the message is prefixed with `path[:line[:column]]: `.
class InputError : public Error {
 public:
  InputError(const std::string& path, const std::string& message, int line = 0, int column = 0);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// A configuration or command-line value out of range: `option 'key' = value: expectation`.
/// The key is the configuration field; the command line names the option that set it instead
/// (apps/cli/main.cpp).
class ConfigError : public Error {
 public:
  ConfigError(const std::string& key, const std::string& value, const std::string& expectation);
  /// A message that does not follow the key/value form (several keys at once, say).
  explicit ConfigError(const std::string& message);
  /// The field, value and expectation; all empty for the free-form message.
  const std::string& key() const { return key_; }
  const std::string& value() const { return value_; }
  const std::string& expectation() const { return expectation_; }

 private:
  std::string key_, value_, expectation_;
};

/// A problem that cannot be planned: a start off the map or inside a wall, no free cell.
class PlanningError : public Error {
 public:
  using Error::Error;
};

/// A number as error messages show it: the shortest form that reads back as the same value
/// (iostream default, 6 significant digits), e.g. "-3", "0.15", "nan".
std::string format_number(double value);

}  // namespace magex
