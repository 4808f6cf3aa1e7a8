// SPDX-License-Identifier: MIT
// `magex compare-trials A B`: whether two trials.csv files hold the same results byte for byte,
// ignoring given columns (by default wall_s, the one column that differs from run to run). With
// --subset, A may hold only some of B's trials (a partial rerun), matched by map, planner, agents
// and trial. Exit status 0 when they agree, 1 when they differ (the differences are printed).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "commands.hpp"
#include "magex/core/error.hpp"
#include "magex/core/files.hpp"

namespace magex::cli {
namespace {

struct CompareOptions {
  std::filesystem::path a;
  std::filesystem::path b;
  std::string ignore = "wall_s";
  bool subset = false;
  int show = 10;
};

// Splits one CSV line into fields, keeping quotes as written (fields are compared as bytes).
std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool in_quotes = false;
  for (const char c : line) {
    if (c == '"')
      in_quotes = !in_quotes;
    if (c == ',' && !in_quotes) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

struct CsvFile {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> line;  // per row: its line number in the file
};

CsvFile read_csv(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  CsvFile file;
  std::size_t at = 0;
  int number = 0;
  while (at < text.size()) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos)
      end = text.size();
    const std::string line = text.substr(at, end - at);
    at = end + 1;
    ++number;
    if (line.empty())
      continue;
    if (file.header.empty()) {
      file.header = split_fields(line);
      continue;
    }
    std::vector<std::string> fields = split_fields(line);
    if (fields.size() != file.header.size()) {
      throw InputError(path.string(),
                       "row has " + std::to_string(fields.size()) + " columns, expected " +
                           std::to_string(file.header.size()) + " as in the header",
                       number);
    }
    file.rows.push_back(std::move(fields));
    file.line.push_back(number);
  }
  if (file.header.empty())
    throw InputError(path.string(), "is empty; expected a trials.csv header");
  return file;
}

int column(const CsvFile& file, const std::filesystem::path& path, const std::string& name) {
  const auto it = std::find(file.header.begin(), file.header.end(), name);
  if (it == file.header.end())
    throw InputError(path.string(), "has no column '" + name + "'");
  return static_cast<int>(it - file.header.begin());
}

void run(const CompareOptions& o) {
  const CsvFile a = read_csv(o.a);
  const CsvFile b = read_csv(o.b);
  if (a.header != b.header) {
    throw InputError(o.a.string(), "has another header than " + o.b.string());
  }
  std::set<int> ignored;
  for (const std::string& name : split_list(o.ignore))
    ignored.insert(column(a, o.a, name));
  const auto describe = [&](const std::vector<std::string>& row) {
    std::string out;
    for (const char* name : {"map", "planner", "agents", "trial"}) {
      const auto it = std::find(a.header.begin(), a.header.end(), name);
      if (it == a.header.end())
        continue;
      out += (out.empty() ? "" : " ") + std::string(name) + " " +
             row[static_cast<std::size_t>(it - a.header.begin())];
    }
    return out;
  };
  int differences = 0;
  const auto compare_rows = [&](std::size_t ra, const std::vector<std::string>& rb) {
    const std::vector<std::string>& row = a.rows[ra];
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (ignored.count(static_cast<int>(c)) || row[c] == rb[c])
        continue;
      if (differences < o.show) {
        std::printf("%s:%d (%s): column '%s' is '%s', in %s '%s'\n", o.a.string().c_str(),
                    a.line[ra], describe(row).c_str(), a.header[c].c_str(), row[c].c_str(),
                    o.b.string().c_str(), rb[c].c_str());
      }
      ++differences;
      return;
    }
  };
  std::size_t compared = 0;
  if (o.subset) {
    using Key = std::tuple<std::string, std::string, std::string, std::string>;
    const int cm = column(a, o.a, "map");
    const int cp = column(a, o.a, "planner");
    const int ca = column(a, o.a, "agents");
    const int ct = column(a, o.a, "trial");
    const auto key = [&](const std::vector<std::string>& r) {
      return Key{r[static_cast<std::size_t>(cm)], r[static_cast<std::size_t>(cp)],
                 r[static_cast<std::size_t>(ca)], r[static_cast<std::size_t>(ct)]};
    };
    std::map<Key, std::size_t> in_b;
    for (std::size_t k = 0; k < b.rows.size(); ++k)
      in_b[key(b.rows[k])] = k;
    for (std::size_t k = 0; k < a.rows.size(); ++k) {
      const auto it = in_b.find(key(a.rows[k]));
      if (it == in_b.end()) {
        if (differences < o.show) {
          std::printf("%s:%d (%s): not in %s\n", o.a.string().c_str(), a.line[k],
                      describe(a.rows[k]).c_str(), o.b.string().c_str());
        }
        ++differences;
        continue;
      }
      compare_rows(k, b.rows[it->second]);
      ++compared;
    }
  } else {
    if (a.rows.size() != b.rows.size()) {
      throw Error("trials differ: " + o.a.string() + " has " + std::to_string(a.rows.size()) +
                  " rows, " + o.b.string() + " " + std::to_string(b.rows.size()));
    }
    for (std::size_t k = 0; k < a.rows.size(); ++k) {
      compare_rows(k, b.rows[k]);
      ++compared;
    }
  }
  if (differences > 0) {
    throw Error("trials differ: " + std::to_string(differences) + " of " +
                std::to_string(a.rows.size()) + " rows of " + o.a.string());
  }
  std::printf("identical: %zu rows, %zu of %zu columns compared (ignored: %s)\n", compared,
              a.header.size() - ignored.size(), a.header.size(),
              o.ignore.empty() ? "none" : o.ignore.c_str());
}

void add_compare_trials_command(CLI::App& parent) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* app = parent.add_subcommand(
      "compare-trials",
      "check that two trials.csv files hold the same results byte for byte, ignoring given "
      "columns; exit status 1 when they differ");
  app->add_option("A", o->a, "trials.csv to check")->required()->check(CLI::ExistingFile);
  app->add_option("B", o->b, "trials.csv to check it against")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("--ignore", o->ignore,
                  "comma-separated columns not compared (empty: compare every column)")
      ->capture_default_str();
  app->add_flag("--subset", o->subset,
                "A holds some of B's trials (matched by map, planner, agents and trial), in any "
                "order");
  app->add_option("--show", o->show, "differences printed at most")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app->callback([o] { run(*o); });
}

const CommandRegistrar registrar("compare-trials", add_compare_trials_command);

}  // namespace
}  // namespace magex::cli
