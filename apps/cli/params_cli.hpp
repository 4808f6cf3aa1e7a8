// SPDX-License-Identifier: MIT
#pragma once

// Command-line options from option tables (magex/core/params.hpp, docs/cli.md): one CLI11 option
// per table row, with the row's help, unit, range or words and the config's current value as the
// default; the value is parsed and range-checked by the table, so that a bad value gets the one
// error grammar `option '--coverage' = 1.5: must be in (0, 1]`.

#include <CLI/CLI.hpp>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "magex/core/params.hpp"

namespace magex::cli {

/// Records that `option` (with "--") of subcommand `app` sets config field `field`, so that a
/// ConfigError naming the field is reported under the option's name (main.cpp).
void note_option_of_field(const CLI::App& app, const std::string& field, const std::string& option);

/// The option of `app` that sets `field`, or empty.
std::string option_of_field(const CLI::App& app, const std::string& field);

/// The help text of a row: its help, then its unit, range or words.
std::string param_help(const params::Spec& spec, params::Kind kind);

/// Which rows of a table a command offers.
struct ParamFilter {
  /// Offer only the rows that this reader reads (Spec::read_by); empty: every row.
  std::string reader;
  /// Offer only these options (without "--"); empty: no restriction.
  std::vector<std::string> only;
  /// Never these options (a command that declares them itself).
  std::vector<std::string> except;
  bool accepts(const params::Spec& spec) const;
};

/// Adds one option per command-line row of `table` that `filter` accepts to `app`, setting the
/// fields of `config` (which must outlive the parse). The default shown is `config`'s value.
template <class C>
void add_params(CLI::App& app, const params::Table<C>& table, C& config,
                const ParamFilter& filter = {}) {
  for (const params::Param<C>& p : table.params()) {
    if (!p.spec.cli || !filter.accepts(p.spec))
      continue;
    const std::string name = "--" + p.spec.option;
    note_option_of_field(app, p.spec.field, name);
    const std::string help = param_help(p.spec, p.kind);
    if (p.kind == params::Kind::kFlag) {
      app.add_flag_function(
          name, [&config, &p](std::int64_t) { p.put(config, params::Value{p.flag_sets}); }, help);
      continue;
    }
    CLI::Option* option = nullptr;
    if (p.kind == params::Kind::kIntegers) {
      // Several values (`--widths 16 16`), each of which may hold commas.
      option = app.add_option_function<std::vector<std::string>>(
          name,
          [&config, &p](const std::vector<std::string>& items) {
            std::string text;
            for (const auto& item : items)
              text += (text.empty() ? "" : " ") + item;
            p.put(config, params::parse_value(p.spec, p.kind, text));
          },
          help);
    } else {
      option = app.add_option_function<std::string>(
          name,
          [&config, &p](const std::string& text) {
            p.put(config, params::parse_value(p.spec, p.kind, text));
          },
          help);
    }
    const std::string shown = params::to_text(p.get(config));
    if (!shown.empty())
      option->default_str(shown);
    switch (p.kind) {
      case params::Kind::kInteger:
        option->type_name("INT");
        break;
      case params::Kind::kReal:
        option->type_name("REAL");
        break;
      case params::Kind::kWord:
        option->type_name("WORD");
        break;
      case params::Kind::kIntegers:
        option->type_name("INT");
        break;
      default:
        option->type_name("TEXT");
        break;
    }
  }
}

/// The options of `table` given on the command line of `app` that no planner in `readers` reads:
/// "--frontier-beta" for `eval --planners hungarian --frontier-beta 2`.
template <class C>
std::vector<std::string> unread_options(const CLI::App& app, const params::Table<C>& table,
                                        const std::vector<std::string>& readers) {
  std::vector<std::string> out;
  for (const params::Param<C>& p : table.params()) {
    if (!p.spec.cli)
      continue;
    const CLI::Option* option = app.get_option_no_throw("--" + p.spec.option);
    if (option == nullptr || option->count() == 0)
      continue;
    bool read = false;
    for (const auto& r : readers)
      read = read || p.spec.read_by(r);
    if (!read)
      out.push_back("--" + p.spec.option);
  }
  return out;
}

}  // namespace magex::cli
