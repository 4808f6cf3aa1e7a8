// SPDX-License-Identifier: MIT
// Option tables (magex/core/params.hpp): ranges, parsing, validation, the identity.
#include "magex/core/params.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "magex/core/error.hpp"

// The rows leave the fields they do not name at their defaults; GCC before 13 warns of each.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace magex {
namespace {

using ::testing::ElementsAre;
using ::testing::Pair;

struct Demo {
  int cells = 10;
  double share = 1.0;
  double weight = 0.5;
  bool all = true;
  std::string mode = "a";
  std::string path;
  int added_later = 0;
};

const params::Table<Demo>& demo_params() {
  using params::Range;
  static const params::Table<Demo> table = [] {
    params::Table<Demo> t;
    t.number(
        {.option = "cells", .field = "cells", .unit = "cells", .range = Range::closed(0, 100)},
        [](auto& c) -> auto& { return c.cells; });
    t.number(
        {.option = "share", .field = "share", .range = Range::open_closed(0, 1)},
        [](auto& c) -> auto& { return c.share; });
    t.number(
        {.option = "weight", .field = "weight", .range = Range::at_least(0)},
        [](auto& c) -> auto& { return c.weight; });
    t.flag(
        {.option = "some-only", .field = "all"}, [](auto& c) -> auto& { return c.all; }, false);
    t.word(
        {.option = "mode", .field = "mode", .words = {"a", "b"}},
        [](const Demo& c) { return c.mode; }, [](Demo& c, const std::string& w) { c.mode = w; });
    t.text(
        {.option = "path", .field = "path", .identity = false},
        [](auto& c) -> auto& { return c.path; });
    t.number(
        {.option = "added-later", .field = "added_later", .recorded_when_default = false},
        [](auto& c) -> auto& { return c.added_later; });
    return t;
  }();
  return table;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Params, RangesDescribeThemselves) {
  EXPECT_EQ(params::Range::open_closed(0, 1).expectation(), "must be in (0, 1]");
  EXPECT_EQ(params::Range::at_least(0).expectation(), "must be >= 0");
  EXPECT_EQ(params::Range::above(0.5).describe(), "> 0.5");
  EXPECT_EQ(params::Range::any().describe(), "");
  EXPECT_FALSE(params::Range::closed(0, 1).contains(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_TRUE(params::Range::closed(0, 1).contains(1.0));
  EXPECT_FALSE(params::Range::open(0, 1).contains(1.0));
}

TEST(Params, SetParsesAndChecksEachValueNamingTheField) {
  Demo d;
  demo_params().set(d, "cells", "42");
  demo_params().set(d, "share", "0.25");
  demo_params().set(d, "mode", "b");
  EXPECT_EQ(d.cells, 42);
  EXPECT_DOUBLE_EQ(d.share, 0.25);
  EXPECT_EQ(d.mode, "b");
  EXPECT_EQ(message_of([&] { demo_params().set(d, "cells", "101"); }),
            "option 'cells' = 101: must be in [0, 100]");
  EXPECT_EQ(message_of([&] { demo_params().set(d, "cells", "4.5"); }),
            "option 'cells' = 4.5: expected an integer in [0, 100]");
  EXPECT_EQ(message_of([&] { demo_params().set(d, "share", "0"); }),
            "option 'share' = 0: must be in (0, 1]");
  EXPECT_EQ(message_of([&] { demo_params().set(d, "share", "lots"); }),
            "option 'share' = lots: expected a number in (0, 1]");
  EXPECT_EQ(message_of([&] { demo_params().set(d, "weight", "inf"); }),
            "option 'weight' = inf: must be finite and >= 0");
  EXPECT_EQ(message_of([&] { demo_params().set(d, "mode", "c"); }),
            "option 'mode' = c: must be one of a, b");
  EXPECT_EQ(d.cells, 42);  // a refused value changes nothing
  EXPECT_THROW(demo_params().set(d, "nope", "1"), std::out_of_range);
}

TEST(Params, ValidateReportsTheFirstFieldOutOfRange) {
  Demo d;
  EXPECT_NO_THROW(demo_params().validate(d));
  d.weight = -1;
  EXPECT_EQ(message_of([&] { demo_params().validate(d); }),
            "option 'weight' = -1: must be finite and >= 0");
  d.weight = 0;
  d.mode = "z";
  EXPECT_EQ(message_of([&] { demo_params().validate(d); }),
            "option 'mode' = z: must be one of a, b");
}

TEST(Params, IdentityLeavesOutNonIdentityRowsAndLateRowsAtTheirDefault) {
  Demo d;
  d.path = "/tmp/x";
  const auto at_default = demo_params().identity(d);
  ASSERT_EQ(at_default.size(), 5u);
  EXPECT_EQ(at_default.back().first, "mode");
  d.added_later = 3;
  const auto changed = demo_params().identity(d);
  ASSERT_EQ(changed.size(), 6u);
  EXPECT_EQ(changed.back().first, "added_later");
  EXPECT_EQ(std::get<std::int64_t>(changed.back().second), 3);
  // The manifest's values hold every row.
  EXPECT_EQ(demo_params().values(d).size(), 7u);
}

TEST(Params, FlagsSetTheirValueAndReadersFilter) {
  const auto* flag = demo_params().find("some-only");
  ASSERT_NE(flag, nullptr);
  EXPECT_EQ(flag->kind, params::Kind::kFlag);
  Demo d;
  flag->put(d, params::Value{flag->flag_sets});
  EXPECT_FALSE(d.all);
  params::Spec spec{.option = "x", .field = "x", .readers = {"frontier"}};
  EXPECT_TRUE(spec.read_by("frontier"));
  EXPECT_FALSE(spec.read_by("hungarian"));
  EXPECT_TRUE(params::Spec{}.read_by("anything"));
  EXPECT_EQ(params::to_text(params::Value{0.15}), "0.15");
  EXPECT_EQ(params::to_text(params::Value{std::int64_t{-3}}), "-3");
}

// A config with the value kinds that are not one plain value: a list, an optional number, an
// optional word, and a word whose row also sets a field that follows from it.
struct Network {
  std::vector<int> widths{32, 32};
  std::optional<double> rate_end;
  std::string rule;  // empty: unset
  std::string set = "small";
  int inputs = 4;
  double prior = 0.0;
};

const params::Table<Network>& network_params() {
  using params::Range;
  static const params::Table<Network> table = [] {
    params::Table<Network> t;
    t.integers(
        {.option = "widths", .field = "widths", .range = Range::at_least(1)},
        [](auto& c) -> auto& { return c.widths; });
    t.optional_number(
        {.option = "rate-end",
         .field = "rate_end",
         .range = Range::above(0),
         .recorded_when_default = false},
        [](auto& c) -> auto& { return c.rate_end; });
    t.optional_word(
        {.option = "rule",
         .field = "rule",
         .words = {"joint", "team"},
         .recorded_when_default = false},
        [](auto& c) -> auto& { return c.rule; });
    t.word(
         {.option = "set", .field = "set", .words = {"small", "large"}},
         [](const Network& c) { return c.set; },
         [](Network& c, const std::string& w) { c.set = w; })
        .then([](Network& c) { c.inputs = c.set == "large" ? 8 : 4; });
    t.number(
         {.option = "prior", .field = "prior", .range = Range::at_least(0)},
         [](auto& c) -> auto& { return c.prior; })
        .check([](const Network& c) -> std::optional<std::string> {
          if (c.prior > 0 && c.set != "large")
            return "needs the large set, not " + c.set;
          return std::nullopt;
        });
    return t;
  }();
  return table;
}

TEST(Params, ListsParseEachItemInRangeFromSpacesOrCommas) {
  Network n;
  network_params().set(n, "widths", "16 8");
  EXPECT_EQ(n.widths, (std::vector<int>{16, 8}));
  network_params().set(n, "widths", "4,2");
  EXPECT_EQ(n.widths, (std::vector<int>{4, 2}));
  EXPECT_EQ(message_of([&] { network_params().set(n, "widths", "16 0"); }),
            "option 'widths' = 0: must be >= 1");
  EXPECT_EQ(message_of([&] { network_params().set(n, "widths", "16 x"); }),
            "option 'widths' = x: expected an integer >= 1");
  EXPECT_EQ(message_of([&] { network_params().set(n, "widths", ""); }),
            "option 'widths' = '': must list at least one integer >= 1");
  EXPECT_EQ(n.widths, (std::vector<int>{4, 2}));  // a refused value changes nothing
  EXPECT_EQ(params::to_text(network_params().find("widths")->get(n)), "4 2");
  n.widths.clear();
  EXPECT_EQ(message_of([&] { network_params().validate(n); }),
            "option 'widths' = '': must list at least one integer >= 1");
}

TEST(Params, OptionalRowsAreUnsetByDefaultAndRecordedOnlyWhenSet) {
  Network n;
  EXPECT_NO_THROW(network_params().validate(n));  // unset is valid
  const auto* rate = network_params().find("rate-end");
  ASSERT_NE(rate, nullptr);
  EXPECT_TRUE(std::holds_alternative<std::monostate>(rate->get(n)));
  EXPECT_EQ(params::to_text(rate->get(n)), "");
  auto keys = [](const auto& identity) {
    std::vector<std::string> out;
    for (const auto& [key, value] : identity)
      out.push_back(key);
    return out;
  };
  EXPECT_THAT(keys(network_params().identity(n)), ElementsAre("widths", "set", "prior"));
  network_params().set(n, "rate-end", "0.001");
  network_params().set(n, "rule", "team");
  ASSERT_TRUE(n.rate_end.has_value());
  EXPECT_DOUBLE_EQ(*n.rate_end, 0.001);
  EXPECT_EQ(n.rule, "team");
  EXPECT_THAT(keys(network_params().identity(n)),
              ElementsAre("widths", "rate_end", "rule", "set", "prior"));
  EXPECT_EQ(message_of([&] { network_params().set(n, "rate-end", "0"); }),
            "option 'rate_end' = 0: must be finite and > 0");
  EXPECT_EQ(message_of([&] { network_params().set(n, "rule", "alone"); }),
            "option 'rule' = alone: must be one of joint, team");
  rate->put(n, params::Value{std::monostate{}});
  EXPECT_FALSE(n.rate_end.has_value());
  n.rule = "alone";
  EXPECT_EQ(message_of([&] { network_params().validate(n); }),
            "option 'rule' = alone: must be one of joint, team");
}

TEST(Params, ARowSetsItsDependentFieldsAndChecksItsConstraint) {
  Network n;
  network_params().set(n, "set", "large");
  EXPECT_EQ(n.inputs, 8);
  network_params().set(n, "prior", "1");
  EXPECT_NO_THROW(network_params().validate(n));
  network_params().set(n, "set", "small");
  EXPECT_EQ(n.inputs, 4);
  EXPECT_EQ(message_of([&] { network_params().validate(n); }),
            "option 'prior' = 1: needs the large set, not small");
}

}  // namespace
}  // namespace magex

#pragma GCC diagnostic pop
