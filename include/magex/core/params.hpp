// SPDX-License-Identifier: MIT
#pragma once

// Option tables: each component names its options once, beside its config struct (name, unit,
// range or allowed words, default, help), and the command line, validate(), the manifest and the
// resume identity all come from that one table. Modelled on OMPL's ParamSet (named, typed
// parameters with ranges attached to a component) and mlpack's parameter checks (one message
// grammar for every bad value). docs/cli.md says how to add an option.

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace magex::params {

/// A list of integers (layer widths).
using Integers = std::vector<std::int64_t>;

/// The value of one option: an integer, a real number, a flag, a word (or free text), a list of
/// integers, or nothing (std::monostate: an optional setting that is unset, its default).
using Value = std::variant<std::int64_t, double, bool, std::string, Integers, std::monostate>;

/// A value as help texts and error messages show it (numbers as magex::format_number does, a
/// list as its items separated by spaces, as typed; unset as "").
std::string to_text(const Value& value);

/// What an option holds; decides how its text is parsed. An optional row (Param::optional) holds
/// a value of its kind or nothing.
enum class Kind { kInteger, kReal, kFlag, kWord, kText, kIntegers };

/// The allowed interval of a number; unbounded by default.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  /// NaN is never contained.
  bool contains(double x) const;
  /// The expectation of an error message: "must be >= 0", "must be in (0, 1]", "must be finite".
  std::string expectation() const;
  /// The range for a help text: ">= 0", "(0, 1]"; empty when unbounded.
  std::string describe() const;

  static Range any() { return {}; }
  static Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity()}; }
  static Range above(double lo) {
    return {lo, std::numeric_limits<double>::infinity(), true, false};
  }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }
  static Range closed_open(double lo, double hi) { return {lo, hi, false, true}; }
  static Range open(double lo, double hi) { return {lo, hi, true, true}; }
};

/// What a table says of one option. Aggregate: write rows with designated initializers.
struct Spec {
  std::string option;              ///< command-line name without "--", e.g. "coverage"
  std::string field;               ///< the config field, e.g. "coverage_target": ConfigError's key
  std::string help;                ///< one line, lower case, no unit or range (those are added)
  std::string unit;                ///< e.g. "cells"; empty for none
  Range range;                     ///< numbers only
  std::vector<std::string> words;  ///< kWord: the allowed words
  /// A valid value other than the default, as typed on the command line: tests change every
  /// option of a table to it (a resume must refuse it). Empty for flags (giving the flag is the
  /// change) and options no test can change alone.
  std::string example;
  std::string key;       ///< the manifest's and the identity's key; empty: `field`
  bool identity = true;  ///< results depend on it: a resumed run must be given the same value
  /// False for options added after runs were recorded: the identity holds them only when not the
  /// default, so that the earlier runs still resume.
  bool recorded_when_default = true;
  bool cli = true;  ///< offered on the command line (false: library-only fields)
  /// The components that read it (planner names for the planner table); empty: all of them.
  std::vector<std::string> readers;

  /// The manifest key: `key`, else `field`.
  const std::string& record_key() const { return key.empty() ? field : key; }
  /// True when `reader` reads this option (always when `readers` is empty).
  bool read_by(std::string_view reader) const;
};

/// One option of a config `C`: its spec and how to read and write the field.
template <class C>
struct Param {
  Spec spec;
  Kind kind = Kind::kText;
  std::function<Value(const C&)> get;
  /// Sets the field from a value of the option's kind (no range check).
  std::function<void(C&, const Value&)> put;
  /// kFlag: the value that giving the flag sets.
  bool flag_sets = true;
  /// The field may be unset (std::optional, an empty word): `get` then gives std::monostate,
  /// which is valid and the default.
  bool optional = false;
  /// A constraint between this field and others (a distance prior needs a feature set with the
  /// distance column): the expectation when `config` breaks it, else nullopt. May be empty.
  std::function<std::optional<std::string>(const C&)> check;
};

/// Throws ConfigError(field, text, expectation) unless `text` is a valid value of `spec` of kind
/// `kind` (a number in range, one of the words); returns it parsed.
Value parse_value(const Spec& spec, Kind kind, const std::string& text);
/// The expectation when `value` is out of `spec`'s range or words; nullopt when valid.
std::optional<std::string> check_value(const Spec& spec, Kind kind, const Value& value);
/// Throws ConfigError naming spec.field when `value` is not valid.
void require_valid(const Spec& spec, Kind kind, const Value& value);
/// Throws ConfigError(spec.field, to_text(value), expectation).
[[noreturn]] void throw_invalid(const Spec& spec, const Value& value,
                                const std::string& expectation);

/// The option table of one config type. Build it once (a function-local static beside the
/// config) with the add functions; then it validates configs, sets fields from text, lists the
/// settings for a manifest and the identity a resumed run must match.
template <class C>
class Table {
 public:
  /// A number field: `access(c)` returns a reference to an arithmetic member of `c` (a generic
  /// lambda `[](auto& c) -> auto& { return c.x; }` serves both constnesses).
  template <class F>
  Table& number(Spec spec, F access) {
    using T = std::remove_cvref_t<decltype(access(std::declval<C&>()))>;
    static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>);
    Param<C> p;
    p.spec = std::move(spec);
    p.kind = number_kind<T>();
    p.get = [access](const C& c) -> Value { return number_value(access(const_cast<C&>(c))); };
    p.put = [access](C& c, const Value& v) { access(c) = number_of<T>(v); };
    params_.push_back(std::move(p));
    return *this;
  }

  /// A flag: giving it sets the bool field to `sets` (false for "--no-x" style flags).
  template <class F>
  Table& flag(Spec spec, F access, bool sets = true) {
    Param<C> p;
    p.spec = std::move(spec);
    p.kind = Kind::kFlag;
    p.flag_sets = sets;
    p.get = [access](const C& c) -> Value { return static_cast<bool>(access(const_cast<C&>(c))); };
    p.put = [access](C& c, const Value& v) { access(c) = std::get<bool>(v); };
    params_.push_back(std::move(p));
    return *this;
  }

  /// A word from spec.words (kept as text by `get`/`put`, e.g. an enum's name).
  Table& word(Spec spec, std::function<std::string(const C&)> get,
              std::function<void(C&, const std::string&)> put) {
    return text_row(std::move(spec), Kind::kWord, std::move(get), std::move(put));
  }

  /// A number that may be unset (its default): `access(c)` returns a reference to a
  /// std::optional of an arithmetic type.
  template <class F>
  Table& optional_number(Spec spec, F access) {
    using O = std::remove_cvref_t<decltype(access(std::declval<C&>()))>;
    using T = typename O::value_type;
    static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>);
    Param<C> p;
    p.spec = std::move(spec);
    p.kind = number_kind<T>();
    p.optional = true;
    p.get = [access](const C& c) -> Value {
      const O& o = access(const_cast<C&>(c));
      if (!o)
        return std::monostate{};
      return number_value(*o);
    };
    p.put = [access](C& c, const Value& v) {
      if (std::holds_alternative<std::monostate>(v)) {
        access(c).reset();
      } else {
        access(c) = number_of<T>(v);
      }
    };
    params_.push_back(std::move(p));
    return *this;
  }

  /// A list of integers, each in spec.range: `access(c)` returns a std::vector reference of an
  /// integral type. Typed as several values (`--widths 16 16`) or one with commas ("16,16").
  template <class F>
  Table& integers(Spec spec, F access) {
    using V = std::remove_cvref_t<decltype(access(std::declval<C&>()))>;
    using T = typename V::value_type;
    static_assert(std::is_integral_v<T> && !std::is_same_v<T, bool>);
    Param<C> p;
    p.spec = std::move(spec);
    p.kind = Kind::kIntegers;
    p.get = [access](const C& c) -> Value {
      const V& list = access(const_cast<C&>(c));
      return Integers(list.begin(), list.end());
    };
    p.put = [access](C& c, const Value& v) {
      const Integers& list = std::get<Integers>(v);
      V& out = access(c);
      out.clear();
      for (const std::int64_t x : list)
        out.push_back(static_cast<T>(x));
    };
    params_.push_back(std::move(p));
    return *this;
  }

  /// A word from spec.words that may be unset: `access(c)` returns a std::string reference,
  /// empty when unset (the default).
  template <class F>
  Table& optional_word(Spec spec, F access) {
    Param<C> p;
    p.spec = std::move(spec);
    p.kind = Kind::kWord;
    p.optional = true;
    p.get = [access](const C& c) -> Value {
      const std::string& w = access(const_cast<C&>(c));
      if (w.empty())
        return std::monostate{};
      return w;
    };
    p.put = [access](C& c, const Value& v) {
      if (std::holds_alternative<std::monostate>(v)) {
        access(c).clear();
      } else {
        access(c) = std::get<std::string>(v);
      }
    };
    params_.push_back(std::move(p));
    return *this;
  }

  /// Makes the last row also set the fields that follow from its own (a feature set's input
  /// count): `derive(c)` runs after each time the row sets its field.
  Table& then(std::function<void(C&)> derive) {
    Param<C>& p = params_.back();
    p.put = [put = std::move(p.put), derive = std::move(derive)](C& c, const Value& v) {
      put(c, v);
      derive(c);
    };
    return *this;
  }

  /// Adds a constraint between the last row's field and others (Param::check): validate()
  /// refuses a config that breaks it, naming the last row's field.
  Table& check(std::function<std::optional<std::string>(const C&)> constraint) {
    params_.back().check = std::move(constraint);
    return *this;
  }

  /// Free text (a path): `access(c)` returns a std::string reference.
  template <class F>
  Table& text(Spec spec, F access) {
    Param<C> p;
    p.spec = std::move(spec);
    p.kind = Kind::kText;
    p.get = [access](const C& c) -> Value { return std::string(access(const_cast<C&>(c))); };
    p.put = [access](C& c, const Value& v) { access(c) = std::get<std::string>(v); };
    params_.push_back(std::move(p));
    return *this;
  }

  /// Free text kept by functions: a composite value as typed ("120x100"), which `put` parses
  /// and refuses with a ConfigError naming spec.field when it is not of the expected form.
  Table& text(Spec spec, std::function<std::string(const C&)> get,
              std::function<void(C&, const std::string&)> put) {
    return text_row(std::move(spec), Kind::kText, std::move(get), std::move(put));
  }

  const std::vector<Param<C>>& params() const { return params_; }

  /// The option named `option` (without "--"), or null.
  const Param<C>* find(std::string_view option) const {
    for (const auto& p : params_) {
      if (p.spec.option == option)
        return &p;
    }
    return nullptr;
  }

  /// Throws ConfigError naming the field of the first option whose value is out of range (or
  /// breaks its row's constraint with other fields).
  void validate(const C& config) const {
    for (const auto& p : params_) {
      const Value v = p.get(config);
      require_valid(p.spec, p.kind, v);
      if (p.check) {
        if (auto why = p.check(config))
          throw_invalid(p.spec, v, *why);
      }
    }
  }

  /// Sets `option` from its text as typed; throws ConfigError naming the field when the text is
  /// not a valid value, and std::out_of_range for an unknown option.
  void set(C& config, std::string_view option, const std::string& text) const {
    const Param<C>* p = find(option);
    if (p == nullptr)
      throw std::out_of_range("no option '" + std::string(option) + "'");
    p->put(config, parse_value(p->spec, p->kind, text));
  }

  /// Every setting as (record key, value), in table order: what a manifest records.
  std::vector<std::pair<std::string, Value>> values(const C& config) const {
    std::vector<std::pair<std::string, Value>> out;
    for (const auto& p : params_)
      out.emplace_back(p.spec.record_key(), p.get(config));
    return out;
  }

  /// The settings a resumed run must match, as (record key, value): the identity options, less
  /// those recorded only when not the default that are at their default.
  std::vector<std::pair<std::string, Value>> identity(const C& config) const {
    static const C defaults{};
    std::vector<std::pair<std::string, Value>> out;
    for (const auto& p : params_) {
      if (!p.spec.identity)
        continue;
      const Value v = p.get(config);
      if (!p.spec.recorded_when_default && v == p.get(defaults))
        continue;
      out.emplace_back(p.spec.record_key(), v);
    }
    return out;
  }

 private:
  // A number field's kind and its Value, both ways: integers as int64, reals as double.
  template <class T>
  static constexpr Kind number_kind() {
    return std::is_integral_v<T> ? Kind::kInteger : Kind::kReal;
  }
  template <class T>
  static Value number_value(T x) {
    if constexpr (std::is_integral_v<T>) {
      return static_cast<std::int64_t>(x);
    } else {
      return static_cast<double>(x);
    }
  }
  template <class T>
  static T number_of(const Value& v) {
    if constexpr (std::is_integral_v<T>) {
      return static_cast<T>(std::get<std::int64_t>(v));
    } else {
      return static_cast<T>(std::get<double>(v));
    }
  }
  // A row whose text `get` and `put` keep (a word or a composite text).
  Table& text_row(Spec spec, Kind kind, std::function<std::string(const C&)> get,
                  std::function<void(C&, const std::string&)> put) {
    Param<C> p;
    p.spec = std::move(spec);
    p.kind = kind;
    p.get = [get = std::move(get)](const C& c) -> Value { return get(c); };
    p.put = [put = std::move(put)](C& c, const Value& v) { put(c, std::get<std::string>(v)); };
    params_.push_back(std::move(p));
    return *this;
  }

  std::vector<Param<C>> params_;
};

}  // namespace magex::params
