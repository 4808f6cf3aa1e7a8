// SPDX-License-Identifier: MIT
#include "magex/exp/trials_csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/core/log.hpp"

namespace magex::exp {
namespace {

constexpr const char* kHeader =
    "map,planner,agents,trial,seed,start_x,start_y,mean_distance,makespan,lower_bound,coverage,"
    "decisions,wall_s,status,explored_rule";
constexpr int kColumns = 15;

std::string fixed(double value, int digits) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, value);
  return buffer;
}

std::string quoted(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += "\"\"";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out + "\"";
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool in_quotes = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (in_quotes) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        in_quotes = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      in_quotes = true;
    } else if (c == ',') {
      fields.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(field);
  return fields;
}

template <typename T>
T parse_number(const std::string& text, const char* column, const std::string& path, int line) {
  T value{};
  const auto* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, value);
  if (result.ec != std::errc() || result.ptr != end) {
    throw InputError(path, "column '" + std::string(column) + "' = '" + text +
                               "': expected a number", line);
  }
  return value;
}

double parse_double(const std::string& text, const char* column, const std::string& path,
                    int line) {
  if (text == "inf") return INFINITY;
  if (text == "nan") return NAN;
  return parse_number<double>(text, column, path, line);
}

}  // namespace

std::string trials_csv_header() { return kHeader; }

std::string to_csv_line(const TrialRow& row) {
  std::ostringstream out;
  out << quoted(row.map) << ',' << quoted(row.planner) << ',' << row.agents << ',' << row.trial
      << ',' << row.seed << ',' << row.start_x << ',' << row.start_y << ','
      << fixed(row.mean_distance, 4) << ',' << fixed(row.makespan, 4) << ','
      << (row.lower_bound ? fixed(*row.lower_bound, 4) : "") << ',' << fixed(row.coverage, 6)
      << ',' << row.decisions << ',' << (row.wall_s ? fixed(*row.wall_s, 4) : "") << ','
      << quoted(row.status) << ',' << quoted(row.explored_rule);
  return out.str();
}

TrialRow parse_trial_row(const std::string& line, const std::string& path, int line_number) {
  const auto f = split_csv(line);
  if (static_cast<int>(f.size()) != kColumns) {
    throw InputError(path, "row has " + std::to_string(f.size()) + " columns, expected " +
                               std::to_string(kColumns), line_number);
  }
  TrialRow row;
  row.map = f[0];
  row.planner = f[1];
  row.agents = parse_number<int>(f[2], "agents", path, line_number);
  row.trial = parse_number<int>(f[3], "trial", path, line_number);
  row.seed = parse_number<std::uint64_t>(f[4], "seed", path, line_number);
  row.start_x = parse_number<int>(f[5], "start_x", path, line_number);
  row.start_y = parse_number<int>(f[6], "start_y", path, line_number);
  row.mean_distance = parse_double(f[7], "mean_distance", path, line_number);
  row.makespan = parse_double(f[8], "makespan", path, line_number);
  if (!f[9].empty()) row.lower_bound = parse_double(f[9], "lower_bound", path, line_number);
  row.coverage = parse_double(f[10], "coverage", path, line_number);
  row.decisions = parse_number<std::int64_t>(f[11], "decisions", path, line_number);
  if (!f[12].empty()) row.wall_s = parse_double(f[12], "wall_s", path, line_number);
  row.status = f[13];
  row.explored_rule = f[14];
  return row;
}

std::vector<TrialRow> read_trials_csv(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  std::vector<TrialRow> rows;
  std::size_t pos = 0;
  int line_number = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    ++line_number;
    if (end == std::string::npos) {
      log_warning(path.string() + ":" + std::to_string(line_number) +
                  ": ignoring an unfinished last line (a write cut short)");
      break;
    }
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    if (line_number == 1) {
      if (line != kHeader) {
        throw InputError(path.string(), "unexpected header '" + line + "', expected '" + kHeader +
                                            "'", 1);
      }
      continue;
    }
    if (line.empty()) continue;
    rows.push_back(parse_trial_row(line, path.string(), line_number));
  }
  return rows;
}

TrialsCsvWriter::TrialsCsvWriter(std::filesystem::path path) : path_(std::move(path)) {
  std::error_code ec;
  if (!std::filesystem::exists(path_, ec) || std::filesystem::file_size(path_, ec) == 0) {
    append_line_durable(path_, kHeader);
  }
}

void TrialsCsvWriter::append(const TrialRow& row) { append_line_durable(path_, to_csv_line(row)); }

}  // namespace magex::exp
