// SPDX-License-Identifier: MIT
#include "magex/exp/map_split.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <set>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"
#include "magex/core/files.hpp"

namespace magex::exp {
namespace {

constexpr std::array<std::string_view, 4> kSplitNames = {"train", "validation", "test", "excluded"};

std::size_t slot(Split split) {
  return static_cast<std::size_t>(split);
}

std::string in_quotes(std::string_view text) {
  return "'" + std::string(text) + "'";
}

// The keys a split file may hold, for the unknown-key message.
std::string known_keys() {
  std::string out = "format, format_version, notes";
  for (const std::string_view name : kSplitNames)
    out += ", " + std::string(name);
  return out;
}

// Parses the JSON text, refusing a key given twice in the top-level object (nlohmann keeps the
// last one silently, which would hide a second, different list of a split).
nlohmann::json parse_json(const std::string& text, const std::string& source) {
  std::set<std::string> seen;
  const nlohmann::json::parser_callback_t refuse_duplicates =
      [&](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
        if (event == nlohmann::json::parse_event_t::key && depth == 1 &&
            !seen.insert(parsed.get<std::string>()).second) {
          throw InputError(source, "key " + in_quotes(parsed.get<std::string>()) +
                                       " is given twice, expected each key once");
        }
        return true;
      };
  try {
    return nlohmann::json::parse(text, refuse_duplicates);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw InputError(source, std::string("malformed JSON (") + e.what() +
                                 "), expected a split file (docs/protocol.md)");
  }
}

// A file name of a list: a non-empty string without folders.
std::string file_name(const nlohmann::json& item, const std::string& source, std::string_view key,
                      std::size_t index) {
  const std::string where = "key " + in_quotes(key) + " item " + std::to_string(index);
  if (!item.is_string()) {
    throw InputError(source, where + ": expected a file name (a string), found " + item.dump());
  }
  const auto name = item.get<std::string>();
  if (name.empty() || name == "." || name == ".." ||
      name.find_first_of("/\\") != std::string::npos) {
    throw InputError(source,
                     where + ": expected a file name without folders, found " + in_quotes(name));
  }
  return name;
}

}  // namespace

std::string_view split_name(Split split) {
  return kSplitNames[slot(split)];
}

std::optional<Split> parse_split(std::string_view name) {
  for (const Split split : kAllSplits) {
    if (split_name(split) == name)
      return split;
  }
  return std::nullopt;
}

MapSplit MapSplit::read(const std::filesystem::path& path) {
  return parse(read_file(path, 1u << 24), path.string());
}

MapSplit MapSplit::parse(const std::string& text, const std::string& source) {
  const nlohmann::json doc = parse_json(text, source);
  if (!doc.is_object()) {
    throw InputError(
        source, "expected a JSON object at the top level, found " + std::string(doc.type_name()));
  }
  for (const auto& [key, value] : doc.items()) {
    (void)value;
    const bool known = key == "format" || key == "format_version" || key == "notes" ||
                       parse_split(key).has_value();
    if (!known) {
      throw InputError(source,
                       "unknown key " + in_quotes(key) + ", expected one of " + known_keys());
    }
  }
  const std::string format_text = "\"" + std::string(kFormatName) + "\"";
  if (!doc.contains("format")) {
    throw InputError(source, "missing key 'format', expected " + format_text);
  }
  if (!doc["format"].is_string() || doc["format"].get<std::string>() != kFormatName) {
    throw InputError(source,
                     "key 'format': expected " + format_text + ", found " + doc["format"].dump());
  }
  if (!doc.contains("format_version")) {
    throw InputError(source,
                     "missing key 'format_version', expected " + std::to_string(kFormatVersion));
  }
  const nlohmann::json& version = doc["format_version"];
  if (!version.is_number_integer() || version.get<std::int64_t>() != kFormatVersion) {
    throw InputError(source, "key 'format_version': expected " + std::to_string(kFormatVersion) +
                                 " (the version this build reads), found " + version.dump());
  }

  MapSplit out;
  out.source_ = source;
  if (doc.contains("notes")) {
    const nlohmann::json& notes = doc["notes"];
    if (!notes.is_array()) {
      throw InputError(source, "key 'notes': expected a list of strings, found " + notes.dump());
    }
    for (std::size_t i = 0; i < notes.size(); ++i) {
      if (!notes[i].is_string()) {
        throw InputError(source, "key 'notes' item " + std::to_string(i) +
                                     ": expected a string, found " + notes[i].dump());
      }
      out.notes_.push_back(notes[i].get<std::string>());
    }
  }
  for (const Split split : kAllSplits) {
    const std::string key(split_name(split));
    if (!doc.contains(key)) {
      throw InputError(source, "missing key " + in_quotes(key) +
                                   ", expected a list of file names (empty if none)");
    }
    const nlohmann::json& list = doc[key];
    if (!list.is_array()) {
      throw InputError(source, "key " + in_quotes(key) + ": expected a list of file names, found " +
                                   std::string(list.type_name()));
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      std::string name = file_name(list[i], source, key, i);
      const auto [it, inserted] = out.by_name_.emplace(name, split);
      if (!inserted) {
        const std::string first(split_name(it->second));
        throw InputError(source, "key " + in_quotes(key) + " item " + std::to_string(i) +
                                     ": file " + in_quotes(name) + " is listed twice (also in " +
                                     in_quotes(first) + "), expected each file in one split once");
      }
      out.files_[slot(split)].push_back(std::move(name));
    }
  }
  return out;
}

std::optional<Split> MapSplit::split_of(const std::filesystem::path& path) const {
  const auto it = by_name_.find(path.filename().string());
  if (it == by_name_.end())
    return std::nullopt;
  return it->second;
}

const std::vector<std::string>& MapSplit::files(Split split) const {
  return files_[slot(split)];
}

std::vector<SplitViolation> check_maps(const MapSplit& split,
                                       const std::vector<std::filesystem::path>& paths,
                                       const std::vector<Split>& allowed, bool allow_unlisted) {
  std::vector<SplitViolation> out;
  for (const std::filesystem::path& path : paths) {
    const std::optional<Split> s = split.split_of(path);
    const bool ok =
        s ? std::find(allowed.begin(), allowed.end(), *s) != allowed.end() : allow_unlisted;
    if (!ok)
      out.push_back(SplitViolation{path, s});
  }
  return out;
}

std::string split_refusal_message(const MapSplit& split,
                                  const std::vector<SplitViolation>& violations,
                                  const std::vector<Split>& allowed, const std::string& what) {
  MAGEX_CHECK(!violations.empty());
  std::string names;
  for (std::size_t i = 0; i < allowed.size(); ++i) {
    if (i > 0)
      names += i + 1 == allowed.size() ? " or " : ", ";
    names += split_name(allowed[i]);
  }
  if (names.empty())
    names = "no";
  std::string found;
  for (const SplitViolation& v : violations) {
    if (!found.empty())
      found += ", ";
    found += v.path.string() + " (" +
             (v.split ? std::string(split_name(*v.split)) : std::string("not listed")) + ")";
  }
  return what + " may use only " + names + " maps of " + split.source() + "; found " + found;
}

}  // namespace magex::exp
