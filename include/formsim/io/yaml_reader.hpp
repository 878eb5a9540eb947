#pragma once
/// @file
/// Typed, located reading of YAML scenario nodes: every error names the file, line:column and key.

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "formsim/core/types.hpp"

namespace formsim {

/// Where a scenario input error is, for callers that want the parts of the message (the Python
/// API's ScenarioError): a place in a file, or the `--set` option, and the key.
struct ScenarioErrorLocation {
  std::string file;    ///< the source named in the message (a path, or a built-in text's name); empty for --set
  int line = 0;        ///< 1-based; 0: unknown
  int column = 0;      ///< 1-based; 0: unknown
  std::string option;  ///< the `--set KEY=VALUE` option blamed; empty if none
  std::string key;     ///< the scenario key (dotted path); empty if none
};

/// A scenario input error; what() is the one-line message "SOURCE:LINE:COL: KEY: problem"
/// (or "--set KEY=VALUE: KEY: problem" for an override).
class ScenarioLoadError : public std::runtime_error {
 public:
  /// Control characters in @p message (a newline in a key, a byte quoted by yaml-cpp) are
  /// escaped, so the message is always one line.
  explicit ScenarioLoadError(const std::string& message, ScenarioErrorLocation where = {})
      : std::runtime_error(OneLine(message)), where_(std::move(where)) {}

  /// The parts of the message, as far as they are known.
  const ScenarioErrorLocation& where() const { return where_; }

  /// @p text with '\n' as "\n", '\t' as "\t" and other control bytes as "\xNN".
  static std::string OneLine(const std::string& text);

 private:
  ScenarioErrorLocation where_;
};

/// The largest scenario file read: 4 MiB. The library's largest file is 3.4 kB; a team of 3000
/// vehicles spelt out one per line is about 200 kB.
constexpr std::uintmax_t kMaxScenarioFileBytes = std::uintmax_t{4} << 20;

/// The whole text of an input file (a scenario, later a study), refused before it is opened if it
/// is not a regular file (a FIFO or /dev/zero would be read forever) and before it is read if it
/// is larger than @p max_bytes.
/// @param kind the file's kind in messages ("scenario").
/// @throws ScenarioLoadError "PATH: not a regular file ...", "PATH: file is N bytes, more than
///         the 4 MiB a scenario may be", or "PATH: cannot open/read the scenario file".
std::string ReadInputFile(const std::string& path, const std::string& kind,
                          std::uintmax_t max_bytes = kMaxScenarioFileBytes);

/// Reads values out of a YAML tree, remembering where each key came from so that errors found
/// later (by Scenario::Validate) can still point at the line.
class YamlReader {
 public:
  /// @param source the file name used in messages (or a description of a built-in text).
  explicit YamlReader(std::string source) : source_(std::move(source)) {}

  /// Declares that @p key (dotted path) was set by `--set` @p option; errors under it name it.
  void MarkOverride(const std::string& key, const std::string& option) { overrides_[key] = option; }

  /// Fails with the location of @p node.
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key,
                         const std::string& problem) const;
  /// Fails at the best known location of @p key: itself, else its closest recorded parent.
  [[noreturn]] void FailKey(const std::string& key, const std::string& problem) const;

  /// Requires a mapping whose keys are all in @p allowed (suggests a near miss for a typo).
  void ExpectMap(const YAML::Node& node, const std::string& key,
                 const std::vector<std::string>& allowed);
  /// Requires a sequence; returns its length. @p min_size / @p max_size bound it (-1: no bound).
  size_t ExpectSeq(const YAML::Node& node, const std::string& key, long min_size = -1,
                   long max_size = -1);

  double Double(const YAML::Node& node, const std::string& key);
  long Int(const YAML::Node& node, const std::string& key);
  /// An integer that fits an int (ids, edge ends): a larger one fails instead of wrapping.
  int SmallInt(const YAML::Node& node, const std::string& key);
  bool Bool(const YAML::Node& node, const std::string& key);
  std::string String(const YAML::Node& node, const std::string& key);
  /// A [north, east] pair.
  Vector2d Vec2(const YAML::Node& node, const std::string& key);
  /// A list of finite numbers of the given size (-1: any).
  std::vector<double> Doubles(const YAML::Node& node, const std::string& key, long size = -1);

  /// Records where @p key is, for FailKey().
  void Remember(const YAML::Node& node, const std::string& key);
  /// Whether @p key, or a key above it, was set by `--set`.
  bool IsOverridden(const std::string& key) const { return OverrideOf(key) != nullptr; }
  /// Whether @p key itself was read from the text (its place is recorded).
  bool IsRecorded(const std::string& key) const { return marks_.count(key) != 0; }

  const std::string& source() const { return source_; }

 private:
  /// The place an error about @p key at @p mark is blamed on.
  ScenarioErrorLocation Locate(const YAML::Mark* mark, const std::string& key) const;
  /// Throws "PLACE: KEY: problem" (KEY "scenario" when empty).
  [[noreturn]] void Throw(const YAML::Mark* mark, const std::string& key,
                          const std::string& problem) const;
  /// The `--set` option of the longest overridden prefix of @p key, or null.
  const std::string* OverrideOf(const std::string& key) const;

  std::string source_;
  std::map<std::string, YAML::Mark> marks_;
  std::map<std::string, std::string> overrides_;
};

/// "parent.child" (or "child" when parent is empty).
std::string JoinKey(const std::string& parent, const std::string& child);
/// "parent[i]".
std::string IndexKey(const std::string& parent, size_t index);

}  // namespace formsim
