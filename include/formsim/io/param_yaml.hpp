#pragma once
/// @file
/// Reading and writing a parameter table's block (core/param_table.hpp) in a scenario's YAML.
/// Ranges are not checked here but by the scenario's Validate (FirstInvalidParam), so that a value
/// given by `--set` and one given in the file meet the same check; the reader remembers where each
/// key was, so that check's message still names file, line and column.

#include <climits>
#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "formsim/core/format.hpp"
#include "formsim/io/yaml_reader.hpp"
#include "formsim/core/param_table.hpp"

namespace formsim {

/// Reads the table's keys present in the mapping @p node (key @p block, "dynamic") into
/// @p owner; keys absent keep their values. The caller checks the mapping's keys (ExpectMap):
/// ReadParams does both, a block read by two tables calls this for each.
template <class Owner, class Preset>
void ReadParamValues(YamlReader& r, const YAML::Node& node, const std::string& block,
                     const ParamTable<Owner, Preset>& table, Owner& owner) {
  for (const auto& row : table) {
    const YAML::Node n = node[row.key];
    if (!n) continue;
    const std::string key = JoinKey(block, row.key);
    if (const auto* e = std::get_if<ParamEnum<Owner>>(&row.member)) {
      const std::string name = r.String(n, key);
      const std::vector<std::string>& names = row.range.choices;
      for (size_t i = 0; i < names.size(); ++i) {
        if (names[i] == name) {
          e->set(owner, static_cast<int>(i));
          break;
        }
        if (i + 1 == names.size()) {
          std::string list;
          for (const std::string& c : names) list += (list.empty() ? "" : ", ") + c;
          r.Fail(n, key, "unknown " + std::string(row.key) + " '" + name + "' (" + list + ")");
        }
      }
      continue;
    }
    std::visit(
        [&](auto m) {
          if constexpr (!std::is_same_v<decltype(m), ParamEnum<Owner>>) {
            auto& v = owner.*m;
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::optional<double>>) {
              v = r.Double(n, key);
            } else if constexpr (std::is_same_v<T, bool>) {
              v = r.Bool(n, key);
            } else if constexpr (std::is_same_v<T, std::string>) {
              v = r.String(n, key);
            } else if constexpr (std::is_same_v<T, Vector2d> || std::is_same_v<T, std::optional<Vector2d>>) {
              v = r.Vec2(n, key);
            } else if constexpr (std::is_same_v<T, Eigen::VectorXd>) {
              const std::vector<double> d = r.Doubles(n, key);
              v = Eigen::Map<const Eigen::VectorXd>(d.data(), static_cast<Eigen::Index>(d.size()));
            } else if constexpr (std::is_same_v<T, int>) {
              // The range is checked by Validate; a value that does not fit an int is refused here,
              // with the same rule, so that it cannot wrap into the range.
              const long i = r.Int(n, key);
              if (i < INT_MIN || i > INT_MAX) {
                r.Fail(n, key, row.range.Rule() + ", got " + std::to_string(i));
              }
              v = static_cast<int>(i);
            } else {  // std::uint64_t, or its optional
              const long i = r.Int(n, key);
              if (i < 0) r.Fail(n, key, "must be an integer >= 0");
              v = static_cast<std::uint64_t>(i);
            }
          }
        },
        row.member);
  }
}

/// Reads the mapping at @p node (key @p block, "dynamic") into @p owner: only the table's keys are
/// allowed (a near miss is suggested); keys absent keep their values.
template <class Owner, class Preset>
void ReadParams(YamlReader& r, const YAML::Node& node, const std::string& block,
                const ParamTable<Owner, Preset>& table, Owner& owner) {
  r.ExpectMap(node, block, ParamKeys(table));
  ReadParamValues(r, node, block, table, owner);
}

/// Writes one row of @p owner as a mapping's entry; an empty override is left out (so that the
/// resolved scenario keeps following its preset, or an absent pair stays absent). Vectors are
/// flow lists.
template <class Owner, class Preset>
void WriteParamRow(YAML::Emitter& out, const Param<Owner, Preset>& row, const Owner& owner) {
  if (std::holds_alternative<ParamEnum<Owner>>(row.member)) {
    out << YAML::Key << row.key << YAML::Value << ParamText(row, owner);
    return;
  }
  std::visit(
      [&](auto m) {
        if constexpr (!std::is_same_v<decltype(m), ParamEnum<Owner>>) {
          const auto& v = owner.*m;
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, double>) {
            out << YAML::Key << row.key << YAML::Value << FormatNumber(v);
          } else if constexpr (std::is_same_v<T, std::optional<double>>) {
            if (v) out << YAML::Key << row.key << YAML::Value << FormatNumber(*v);
          } else if constexpr (std::is_same_v<T, std::optional<std::uint64_t>>) {
            if (v) out << YAML::Key << row.key << YAML::Value << *v;
          } else if constexpr (std::is_same_v<T, Vector2d> || std::is_same_v<T, Eigen::VectorXd>) {
            out << YAML::Key << row.key << YAML::Value << YAML::Flow << YAML::BeginSeq;
            for (Eigen::Index i = 0; i < v.size(); ++i) out << FormatNumber(v(i));
            out << YAML::EndSeq;
          } else if constexpr (std::is_same_v<T, std::optional<Vector2d>>) {
            if (v) out << YAML::Key << row.key << YAML::Value << YAML::Flow << YAML::BeginSeq << FormatNumber((*v)(0)) << FormatNumber((*v)(1)) << YAML::EndSeq;
          } else {  // bool, std::string, int, std::uint64_t
            out << YAML::Key << row.key << YAML::Value << v;
          }
        }
      },
      row.member);
}

/// Writes the table's keys of @p owner as a mapping's entries, in the table's order
/// (WriteParamRow).
template <class Owner, class Preset>
void WriteParams(YAML::Emitter& out, const ParamTable<Owner, Preset>& table, const Owner& owner) {
  for (const auto& row : table) WriteParamRow(out, row, owner);
}

}  // namespace formsim
