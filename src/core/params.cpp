// SPDX-License-Identifier: MIT
#include "magex/core/params.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdlib>

#include "magex/core/error.hpp"

namespace magex::params {
namespace {

std::string bound(double x) {
  return format_number(x);
}

// " in [0, 1]" or " >= 0" after "expected a number"; empty when unbounded.
std::string range_tail(const Range& range) {
  const std::string d = range.describe();
  if (d.empty())
    return d;
  return (d[0] == '(' || d[0] == '[') ? " in " + d : " " + d;
}

std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words)
    out += (out.empty() ? "" : ", ") + w;
  return out;
}

}  // namespace

std::string to_text(const Value& value) {
  if (const auto* i = std::get_if<std::int64_t>(&value))
    return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&value))
    return format_number(*d);
  if (const auto* b = std::get_if<bool>(&value))
    return *b ? "true" : "false";
  if (const auto* list = std::get_if<Integers>(&value)) {
    std::string out;
    for (const std::int64_t x : *list)
      out += (out.empty() ? "" : " ") + std::to_string(x);
    return out;
  }
  if (std::holds_alternative<std::monostate>(value))
    return "";
  return std::get<std::string>(value);
}

bool Range::contains(double x) const {
  if (std::isnan(x))
    return false;
  if (lo_open ? !(x > lo) : !(x >= lo))
    return false;
  if (hi_open ? !(x < hi) : !(x <= hi))
    return false;
  return true;
}

std::string Range::describe() const {
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    return std::string(lo_open ? "(" : "[") + bound(lo) + ", " + bound(hi) + (hi_open ? ")" : "]");
  }
  if (has_lo)
    return (lo_open ? "> " : ">= ") + bound(lo);
  if (has_hi)
    return (hi_open ? "< " : "<= ") + bound(hi);
  return "";
}

std::string Range::expectation() const {
  const std::string d = describe();
  if (d.empty())
    return "must be a finite number";
  if (d[0] == '(' || d[0] == '[')
    return "must be in " + d;
  return "must be " + d;
}

bool Spec::read_by(std::string_view reader) const {
  return readers.empty() || std::find(readers.begin(), readers.end(), reader) != readers.end();
}

std::optional<std::string> check_value(const Spec& spec, Kind kind, const Value& value) {
  // Unset: only an optional row's value, and its default.
  if (std::holds_alternative<std::monostate>(value))
    return std::nullopt;
  switch (kind) {
    case Kind::kIntegers: {
      const auto& list = std::get<Integers>(value);
      if (list.empty())
        return "must list at least one integer" + range_tail(spec.range);
      for (const std::int64_t x : list) {
        if (!spec.range.contains(static_cast<double>(x)))
          return "must list integers" + range_tail(spec.range);
      }
      return std::nullopt;
    }
    case Kind::kInteger: {
      const auto x = static_cast<double>(std::get<std::int64_t>(value));
      if (!spec.range.contains(x))
        return spec.range.expectation();
      return std::nullopt;
    }
    case Kind::kReal: {
      const double x = std::get<double>(value);
      if (!std::isfinite(x) || !spec.range.contains(x)) {
        // An unbounded side would let infinity through: say that it must be finite.
        if (!std::isfinite(spec.range.hi) && std::isfinite(spec.range.lo)) {
          return "must be finite and " + spec.range.describe();
        }
        return spec.range.expectation();
      }
      return std::nullopt;
    }
    case Kind::kWord: {
      const auto& w = std::get<std::string>(value);
      if (std::find(spec.words.begin(), spec.words.end(), w) == spec.words.end()) {
        return "must be one of " + joined(spec.words);
      }
      return std::nullopt;
    }
    case Kind::kFlag:
    case Kind::kText:
      return std::nullopt;
  }
  return std::nullopt;
}

void require_valid(const Spec& spec, Kind kind, const Value& value) {
  if (auto why = check_value(spec, kind, value))
    throw_invalid(spec, value, *why);
}

void throw_invalid(const Spec& spec, const Value& value, const std::string& expectation) {
  const std::string text = to_text(value);
  throw ConfigError(spec.field, text.empty() ? "''" : text, expectation);
}

Value parse_value(const Spec& spec, Kind kind, const std::string& text) {
  Value value;
  switch (kind) {
    case Kind::kIntegers: {
      // Items separated by commas or spaces; each one an integer in the range.
      Integers list;
      std::string item;
      const auto take = [&] {
        if (item.empty())
          return;
        list.push_back(std::get<std::int64_t>(parse_value(spec, Kind::kInteger, item)));
        item.clear();
      };
      for (const char c : text) {
        if (c == ',' || c == ' ') {
          take();
        } else {
          item += c;
        }
      }
      take();
      value = std::move(list);
      break;
    }
    case Kind::kInteger: {
      std::int64_t x = 0;
      const char* end = text.data() + text.size();
      const auto [ptr, ec] = std::from_chars(text.data(), end, x);
      if (text.empty() || ec != std::errc() || ptr != end) {
        throw ConfigError(spec.field, text.empty() ? "''" : text,
                          "expected an integer" + range_tail(spec.range));
      }
      value = x;
      break;
    }
    case Kind::kReal: {
      errno = 0;
      char* end = nullptr;
      const double x = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
        throw ConfigError(spec.field, text.empty() ? "''" : text,
                          "expected a number" + range_tail(spec.range));
      }
      value = x;
      break;
    }
    case Kind::kFlag:
      if (text == "true" || text == "1") {
        value = true;
      } else if (text == "false" || text == "0") {
        value = false;
      } else {
        throw ConfigError(spec.field, text, "expected true or false");
      }
      break;
    case Kind::kWord:
    case Kind::kText:
      value = text;
      break;
  }
  if (auto why = check_value(spec, kind, value))
    throw ConfigError(spec.field, text.empty() ? "''" : text, *why);
  return value;
}

}  // namespace magex::params
