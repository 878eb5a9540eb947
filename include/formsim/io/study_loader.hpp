#pragma once
/// @file
/// Study files (YAML): a parameter sweep and Monte-Carlo over scenario keys, and its
/// expansion into runs.
///
/// A study names a scenario (or the built-in report scenario), the plants, fixed `--set`
/// overrides, a full-factorial grid and random samples over scenario keys. Every run is the base
/// scenario with `KEY=VALUE` overrides, read by the scenario loader as `--set` options are, so a
/// run is exactly what `formsim run SCENARIO --set ...` would fly.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace formsim {

/// One value of a swept key.
struct StudyValue {
  std::string yaml;  ///< the value as YAML text, as it goes into `KEY=VALUE`
  std::string cell;  ///< the value in runs.csv: a scalar's text; a list's entries joined by spaces
};

/// A grid key: the run's value is one of `values`.
struct GridKey {
  std::string key;  ///< a `--set` key, e.g. "controller.gain"
  std::string where;  ///< "FILE:LINE:COL" of the key, for messages
  std::vector<StudyValue> values;
};

/// A random key: one draw per sample, per component for a vector key.
struct RandomKey {
  enum class Kind { kUniform, kIntegers };
  std::string key;
  std::string where;  ///< "FILE:LINE:COL" of the key, for messages
  Kind kind = Kind::kUniform;
  bool vector = false;      ///< lo/hi were lists: the value is a list of that size
  std::vector<double> lo;   ///< per component (one for a scalar key)
  std::vector<double> hi;   ///< per component, >= lo
};

/// What a study keeps of each run besides its resolved scenario and result.json.
enum class StudyKeep { kNone, kSummary, kAll };

/// The study file's contents, checked.
struct Study {
  std::string source;       ///< the study file's path, as given
  std::string name;
  std::string description;
  /// The scenario file, resolved against the study file's folder and made absolute; empty: the
  /// built-in report scenario.
  std::optional<std::string> scenario_path;
  std::vector<std::string> plants;
  /// Fixed overrides, `KEY=VALUE`, in file order.
  std::vector<std::string> set;
  std::vector<std::string> set_where;  ///< "FILE:LINE:COL" of each `set` key
  std::vector<GridKey> grid;  ///< in file order; the last key varies fastest
  int random_count = 0;       ///< samples per grid point (0: no random block, one sample)
  std::uint64_t random_seed = 0;
  std::vector<RandomKey> random_keys;  ///< in file order
  StudyKeep keep = StudyKeep::kSummary;
};

/// One run of a study.
struct StudyRun {
  long index = 0;          ///< position in the study's order
  std::string run_id;      ///< zero-padded index (at least 4 digits)
  std::string plant;
  long grid_index = 0;     ///< which grid combination
  long sample_index = 0;   ///< which random sample
  /// `KEY=VALUE` overrides: the study's `set`, then the grid keys, then the random keys.
  std::vector<std::string> overrides;
  /// One cell per swept key (grid keys, then random keys), as in runs.csv.
  std::vector<std::string> cells;
};

/// The largest number of runs a study may expand to.
inline constexpr long kMaxStudyRuns = 10000000;

/// Reads and checks a study file. @p plant_names are the plants `plants` may name.
/// @throws ScenarioLoadError "FILE:LINE:COL: KEY: problem" for anything wrong in the file.
Study LoadStudyFile(const std::string& path, const std::vector<std::string>& plant_names);

/// The same for YAML text; @p source names it in messages and relative scenario paths are
/// resolved against its folder.
Study LoadStudyText(const std::string& text, const std::string& source,
                    const std::vector<std::string>& plant_names);

/// The swept keys in column order: grid keys, then random keys.
std::vector<std::string> SweptKeys(const Study& study);

/// Number of runs: grid combinations x samples x plants.
long StudyRunCount(const Study& study);

/// Every run, in order: index = (grid combination * samples + sample) * plants + plant. Random
/// samples are drawn from `random.seed` alone (std::mt19937_64, sample by sample, key by key,
/// component by component), the same for every grid point, whatever shard asks.
std::vector<StudyRun> ExpandStudy(const Study& study);

/// The run's random value of a uniform draw: lo + (hi - lo) u with u = (x >> 11) 2^-53 in [0, 1);
/// of an integer draw: lo + x mod (hi - lo + 1). Defined here (not by std::*_distribution) so
/// that every standard library draws the same samples.
double DrawUniform(std::uint64_t x, double lo, double hi);
long long DrawInteger(std::uint64_t x, long long lo, long long hi);

/// The shortest text of @p value that reads back as the same double (std::to_chars).
std::string ShortestDouble(double value);

}  // namespace formsim
