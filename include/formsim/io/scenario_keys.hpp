#pragma once
/// @file
/// The reference of every scenario key, drawn from the parameter tables that loading, `--set`,
/// the resolved copy and validation read (`formsim keys`, docs/scenario-keys.md).

#include <string>
#include <vector>

namespace formsim {

/// One key of the reference: its dotted path ("estimator.fuse_every", "vehicles[].bias_ne_mps"),
/// unit, range, default and one line of doc.
struct ScenarioKeyDoc {
  std::string key;
  std::string unit;
  std::string range;
  std::string default_text;
  std::string doc;
};

/// The keys of one block of a scenario ("estimator"), in the order the resolved copy writes them.
struct ScenarioKeyFamily {
  std::string name;  ///< the block's path ("estimator", "vehicles[].bias"; "(top level)")
  std::string about; ///< one sentence on the block
  std::vector<ScenarioKeyDoc> keys;
};

/// Every family of scenario keys that a parameter table holds.
std::vector<ScenarioKeyFamily> ScenarioKeyReference();

/// The reference as plain text: a line per key (key, unit, range, default, doc), families apart.
std::string ScenarioKeysText();

/// The reference as a Markdown page: a title, an intro sentence, one table per family.
std::string ScenarioKeysMarkdown();

}  // namespace formsim
