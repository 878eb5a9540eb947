#pragma once
/// @file
/// Reading and writing a parameter table's block (sim/param_table.hpp) in a scenario's YAML.
/// Ranges are not checked here but by the scenario's Validate (FirstInvalidParam), so that a value
/// given by `--set` and one given in the file meet the same check; the reader remembers where each
/// key was, so that check's message still names file, line and column.

#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>

#include <yaml-cpp/yaml.h>

#include "formsim/core/format.hpp"
#include "formsim/io/yaml_reader.hpp"
#include "formsim/sim/param_table.hpp"

namespace formsim {

/// Reads the mapping at @p node (key @p block, "dynamic") into @p owner: only the table's keys are
/// allowed (a near miss is suggested); keys absent keep their values.
template <class Owner, class Preset>
void ReadParams(YamlReader& r, const YAML::Node& node, const std::string& block,
                const ParamTable<Owner, Preset>& table, Owner& owner) {
  r.ExpectMap(node, block, ParamKeys(table));
  for (const auto& row : table) {
    const YAML::Node n = node[row.key];
    if (!n) continue;
    const std::string key = JoinKey(block, row.key);
    std::visit(
        [&](auto m) {
          auto& v = owner.*m;
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::optional<double>>) {
            v = r.Double(n, key);
          } else if constexpr (std::is_same_v<T, bool>) {
            v = r.Bool(n, key);
          } else if constexpr (std::is_same_v<T, std::string>) {
            v = r.String(n, key);
          } else {  // std::uint64_t, or its optional
            const long i = r.Int(n, key);
            if (i < 0) r.Fail(n, key, "must be an integer >= 0");
            v = static_cast<std::uint64_t>(i);
          }
        },
        row.member);
  }
}

/// Writes the table's keys of @p owner as a mapping's entries, in the table's order; an empty
/// override is left out (so that the resolved scenario keeps following its preset).
template <class Owner, class Preset>
void WriteParams(YAML::Emitter& out, const ParamTable<Owner, Preset>& table, const Owner& owner) {
  for (const auto& row : table) {
    std::visit(
        [&](auto m) {
          const auto& v = owner.*m;
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, double>) {
            out << YAML::Key << row.key << YAML::Value << FormatNumber(v);
          } else if constexpr (std::is_same_v<T, std::optional<double>>) {
            if (v) out << YAML::Key << row.key << YAML::Value << FormatNumber(*v);
          } else if constexpr (std::is_same_v<T, std::optional<std::uint64_t>>) {
            if (v) out << YAML::Key << row.key << YAML::Value << *v;
          } else {  // bool, std::string, std::uint64_t
            out << YAML::Key << row.key << YAML::Value << v;
          }
        },
        row.member);
  }
}

}  // namespace formsim
