// SPDX-License-Identifier: MIT
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace magex::exp {

/// The role of a map in the evaluation protocol (docs/protocol.md): train on `kTrain`, select
/// (checkpoints, hyper-parameters) on `kValidation`, report once per shipped candidate on
/// `kTest`; `kExcluded` files are not maps (ground-truth images) and are never run.
enum class Split { kTrain, kValidation, kTest, kExcluded };

/// Every split, in file order.
inline constexpr std::array<Split, 4> kAllSplits = {Split::kTrain, Split::kValidation, Split::kTest,
                                                    Split::kExcluded};

/// The split's name in the file: "train", "validation", "test" or "excluded".
std::string_view split_name(Split split);

/// The split named `name`, or empty when it is not one of the four names.
std::optional<Split> parse_split(std::string_view name);

/// The assignment of map files to splits, read from a split file such as configs/splits.json:
///
///     {"format": "magex-map-split", "format_version": 1,
///      "notes": ["free text", ...],            (optional)
///      "train": ["lab_f_scan.png", ...], "validation": [...], "test": [...], "excluded": [...]}
///
/// Maps are keyed by file name (no folders), so the same file read from any folder has the same
/// split. Value type; immutable after reading.
class MapSplit {
 public:
  /// The format name the file's "format" field must hold.
  static constexpr std::string_view kFormatName = "magex-map-split";
  /// The format version this build reads.
  static constexpr int kFormatVersion = 1;

  /// Reads and validates a split file. Throws InputError naming the file, the key and what was
  /// expected: unreadable or malformed JSON, a missing or wrong format or version, a missing or
  /// unknown key (a misspelt split name), a key given twice, a list that is not of file names,
  /// a file listed twice (in one split or in two).
  static MapSplit read(const std::filesystem::path& path);
  /// As read, from text; `source` names it in messages.
  static MapSplit parse(const std::string& text, const std::string& source);

  /// The split of a map by its file name (`path.filename()`, folders ignored, case-sensitive),
  /// or empty when the file is not listed.
  std::optional<Split> split_of(const std::filesystem::path& path) const;
  /// The file names of one split, in file order.
  const std::vector<std::string>& files(Split split) const;
  /// Number of files listed in all splits.
  std::size_t size() const { return by_name_.size(); }
  /// Free-text notes of the file (reasons for the assignment), possibly empty.
  const std::vector<std::string>& notes() const { return notes_; }
  /// The file the split was read from (or the `source` given to parse).
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::array<std::vector<std::string>, 4> files_;
  std::map<std::string, Split, std::less<>> by_name_;
  std::vector<std::string> notes_;
};

/// A map a command may not use: its path and its split, or no split when it is not listed.
struct SplitViolation {
  std::filesystem::path path;
  std::optional<Split> split;
};

/// The paths whose split is not in `allowed`, in the order given; with `allow_unlisted`, paths
/// the split does not list pass. Empty when every path is allowed. A command refuses to run on
/// a non-empty result (split_refusal_message words its error line).
std::vector<SplitViolation> check_maps(const MapSplit& split,
                                       const std::vector<std::filesystem::path>& paths,
                                       const std::vector<Split>& allowed,
                                       bool allow_unlisted = false);

/// One line for a refusal: `<what> may use only <allowed> maps of <source>; found <path> (test),
/// <path> (not listed)`. Precondition: violations not empty.
std::string split_refusal_message(const MapSplit& split,
                                  const std::vector<SplitViolation>& violations,
                                  const std::vector<Split>& allowed, const std::string& what);

}  // namespace magex::exp
