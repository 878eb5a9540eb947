#pragma once
/// @file
/// Parameter tables: one row per scenario key of a parameter family (as PX4's parameter
/// definitions and MuJoCo's attribute tables). A row names the key, the struct member it fills,
/// its unit, its range and a one-line doc. The default is the member's in-class initialiser, read
/// from a default-constructed struct (ParamDefaultText), so it too is written once.
///
/// Everything that handles the family loops over its table: the allowed-key list (ParamKeys),
/// validation (FirstInvalidParam), reading and writing YAML (io/param_yaml.hpp), and, for a row
/// that overrides a preset's field, applying the override (ApplyParamOverrides) and checking the
/// preset itself (FirstInvalidPresetField). A new key is one row plus its member.
///
/// Pure: the standard library only (and core's number formatting).

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "formsim/core/format.hpp"

namespace formsim {

/// The values a key may take: a finite number in an interval (either end open, closed or
/// unbounded), or, for a string, one of a list of choices (empty list: any string).
struct ParamRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  std::vector<std::string> choices;

  static ParamRange Any() { return {}; }  ///< any finite number, any string
  static ParamRange Positive() { return Interval(0.0, Inf(), true); }         ///< > 0
  static ParamRange NonNegative() { return Interval(0.0, Inf(), false); }     ///< >= 0
  static ParamRange LeftOpen(double lo, double hi) { return Interval(lo, hi, true); }  ///< (lo, hi]
  static ParamRange Closed(double lo, double hi) { return Interval(lo, hi, false); }   ///< [lo, hi]
  static ParamRange OneOf(std::vector<std::string> names) {
    ParamRange r;
    r.choices = std::move(names);
    return r;
  }

  bool Contains(double v) const {
    return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  bool Contains(const std::string& s) const {
    if (choices.empty()) return true;
    for (const std::string& c : choices) {
      if (c == s) return true;
    }
    return false;
  }

  /// What the rule asks, as a message's predicate: "must be a finite number > 0",
  /// "must be in (0, 80]", "must be one of a, b".
  std::string Rule() const {
    if (!choices.empty()) {
      std::string list;
      for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + c;
      return "must be one of " + list;
    }
    if (std::isinf(hi)) {
      if (std::isinf(lo)) return "must be a finite number";
      return std::string("must be a finite number ") + (lo_open ? "> " : ">= ") + FormatNumber(lo);
    }
    if (std::isinf(lo)) {
      return std::string("must be a finite number ") + (hi_open ? "< " : "<= ") + FormatNumber(hi);
    }
    return std::string("must be in ") + (lo_open ? "(" : "[") + FormatNumber(lo) + ", " +
           FormatNumber(hi) + (hi_open ? ")" : "]");
  }

 private:
  static double Inf() { return std::numeric_limits<double>::infinity(); }
  static ParamRange Interval(double lo, double hi, bool lo_open) {
    ParamRange r;
    r.lo = lo;
    r.hi = hi;
    r.lo_open = lo_open;
    return r;
  }
};

/// A table without presets to override (the second parameter of Param).
struct NoPreset {};

/// One key of the family whose values live in an @p Owner. A std::optional member is an override:
/// empty means "the preset's value" (or, for seed-like keys, "the value given elsewhere").
template <class Owner, class Preset = NoPreset>
struct Param {
  using Member =
      std::variant<double Owner::*, std::optional<double> Owner::*, bool Owner::*,
                   std::string Owner::*, std::uint64_t Owner::*, std::optional<std::uint64_t> Owner::*>;

  const char* key;     ///< the name under the family's block, "velocity_time_constant_s"
  Member member;       ///< where the value lives
  const char* unit;    ///< "s", "1/s^2", "" for none
  ParamRange range;    ///< numbers: the interval; strings: the choices; bools: unused
  const char* doc;     ///< one line
  /// For an override of a preset (a std::optional<double> member): the field of the preset it
  /// replaces (FieldOf<...>); null otherwise.
  double& (*preset_field)(Preset&) = nullptr;
};

template <class Owner, class Preset = NoPreset>
using ParamTable = std::vector<Param<Owner, Preset>>;

/// The field reached from a struct by a path of member pointers, as a function a table row can
/// hold: FieldOf<&A::b, &B::c> returns a.b.c.
template <auto... path, class Target>
double& FieldOf(Target& target) {
  return (target .* ... .* path);
}

/// The table's keys, in its order (the allowed-key list of the block).
template <class Owner, class Preset>
std::vector<std::string> ParamKeys(const ParamTable<Owner, Preset>& table) {
  std::vector<std::string> keys;
  for (const auto& row : table) keys.emplace_back(row.key);
  return keys;
}

/// What is wrong with @p row's value in @p owner ("must be ..., got x"), or empty when it is in
/// range (an empty override always is).
template <class Owner, class Preset>
std::optional<std::string> ParamProblem(const Param<Owner, Preset>& row, const Owner& owner) {
  const auto number = [&](double v) -> std::optional<std::string> {
    if (row.range.Contains(v)) return std::nullopt;
    return row.range.Rule() + ", got " + FormatNumber(v);
  };
  return std::visit(
      [&](auto m) -> std::optional<std::string> {
        const auto& v = owner.*m;
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>) {
          return number(v);
        } else if constexpr (std::is_same_v<T, std::optional<double>>) {
          return v ? number(*v) : std::nullopt;
        } else if constexpr (std::is_same_v<T, std::uint64_t>) {
          return number(static_cast<double>(v));
        } else if constexpr (std::is_same_v<T, std::optional<std::uint64_t>>) {
          return v ? number(static_cast<double>(*v)) : std::nullopt;
        } else if constexpr (std::is_same_v<T, std::string>) {
          if (row.range.Contains(v)) return std::nullopt;
          return row.range.Rule() + ", got '" + v + "'";
        } else {
          return std::nullopt;  // bool: both values are fine
        }
      },
      row.member);
}

/// The first row of @p table whose value in @p owner is out of range, as
/// ("<prefix>.<key>", problem); empty when all are fine.
template <class Owner, class Preset>
std::optional<std::pair<std::string, std::string>> FirstInvalidParam(
    const ParamTable<Owner, Preset>& table, const Owner& owner, const std::string& prefix) {
  for (const auto& row : table) {
    if (auto problem = ParamProblem(row, owner)) return {{prefix + "." + row.key, *problem}};
  }
  return std::nullopt;
}

/// Writes every override given in @p owner into the field of @p preset it replaces.
template <class Owner, class Preset>
void ApplyParamOverrides(const ParamTable<Owner, Preset>& table, const Owner& owner,
                         Preset& preset) {
  for (const auto& row : table) {
    if (!row.preset_field) continue;
    if (const auto* m = std::get_if<std::optional<double> Owner::*>(&row.member)) {
      if (const std::optional<double>& v = owner.**m) row.preset_field(preset) = *v;
    }
  }
}

/// The first field of @p preset that an override row covers and whose value is outside that
/// row's range, as ("<prefix>.<key>", problem); empty when all are fine. A preset obeys the same
/// rules as the keys that override it.
template <class Owner, class Preset>
std::optional<std::pair<std::string, std::string>> FirstInvalidPresetField(
    const ParamTable<Owner, Preset>& table, Preset preset, const std::string& prefix) {
  for (const auto& row : table) {
    if (!row.preset_field) continue;
    const double v = row.preset_field(preset);
    if (!row.range.Contains(v)) {
      return {{prefix + "." + row.key, row.range.Rule() + ", got " + FormatNumber(v)}};
    }
  }
  return std::nullopt;
}

/// A member's value as text: numbers as FormatNumber writes them, bools as true/false, strings
/// as they are, integers in decimal (the member types a row may point to, optionals aside).
template <class T>
std::string ParamValueText(const T& v) {
  if constexpr (std::is_same_v<T, double>) {
    return FormatNumber(v);
  } else if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else if constexpr (std::is_same_v<T, std::string>) {
    return v;
  } else {
    static_assert(std::is_same_v<T, std::uint64_t>, "a new row type");
    return std::to_string(v);
  }
}

/// Whether T is a std::optional (the override rows' members).
template <class T>
struct IsOptionalParam : std::false_type {};
template <class T>
struct IsOptionalParam<std::optional<T>> : std::true_type {};

/// The default of @p row as text: the in-class initialiser of its member ("0.002", "true",
/// "report-quad"), or "(preset)" / "(unset)" for an empty override.
template <class Owner, class Preset>
std::string ParamDefaultText(const Param<Owner, Preset>& row) {
  const Owner defaults{};
  return std::visit(
      [&](auto m) -> std::string {
        const auto& v = defaults.*m;
        using T = std::decay_t<decltype(v)>;
        if constexpr (!IsOptionalParam<T>::value) {
          return ParamValueText(v);
        } else {
          if (v) return "(set)";  // an optional with an in-class value: unusual, but shown
          return row.preset_field ? "(preset)" : "(unset)";
        }
      },
      row.member);
}

}  // namespace formsim
