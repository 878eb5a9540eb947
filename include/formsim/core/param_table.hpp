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
/// Rows may hold numbers, integers, switches, strings, enumerations (a choice of names) and
/// vectors (Vector2d, Eigen::VectorXd; a std::optional<Vector2d> is a pair that may be absent): a
/// vector's range applies to each of its entries, and a problem names the entry
/// ("vehicles[0].bias_ne_mps[0]").
///
/// Pure: Eigen and the standard library only (and core's number formatting). Each family's table
/// sits beside its struct in the lowest layer that owns the struct, so that the struct's Validate
/// and the scenario's checks read the same ranges.

#include <climits>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Dense>

#include "formsim/core/format.hpp"
#include "formsim/core/types.hpp"

namespace formsim {

/// The values a key may take: a finite number in an interval (either end open, closed or
/// unbounded), or, for a string, one of a list of choices (empty list: any string).
struct ParamRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  std::vector<std::string> choices;
  /// Integer rows: the rule reads "must be in lo..hi".
  bool integer = false;
  /// Vector rows: when set, a bad entry is reported against the whole vector with this predicate
  /// ("is not positive definite and bounded"), not against the entry.
  std::string violation;

  static ParamRange Any() { return {}; }  ///< any finite number, any string
  static ParamRange Positive() { return Interval(0.0, Inf(), true); }         ///< > 0
  static ParamRange NonNegative() { return Interval(0.0, Inf(), false); }     ///< >= 0
  static ParamRange LeftOpen(double lo, double hi) { return Interval(lo, hi, true); }  ///< (lo, hi]
  static ParamRange Closed(double lo, double hi) { return Interval(lo, hi, false); }   ///< [lo, hi]
  static ParamRange Open(double lo, double hi) {  ///< (lo, hi)
    ParamRange r = Interval(lo, hi, true);
    r.hi_open = true;
    return r;
  }
  static ParamRange RightOpen(double lo, double hi) {  ///< [lo, hi)
    ParamRange r = Interval(lo, hi, false);
    r.hi_open = true;
    return r;
  }
  /// Whole numbers lo..hi (both included).
  static ParamRange Integers(double lo, double hi) {
    ParamRange r = Interval(lo, hi, false);
    r.integer = true;
    return r;
  }
  /// Every entry of a vector in (0, hi], reported against the whole vector: a diagonal
  /// covariance that is positive definite and bounded.
  static ParamRange PositiveDiagonal(double hi) {
    ParamRange r = Interval(0.0, hi, true);
    r.violation = "is not positive definite and bounded";
    return r;
  }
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
    if (integer && std::isfinite(lo) && std::isfinite(hi)) return "must be in " + IntegerSpan();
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

  /// An integer range's ends in decimal: "1..1000000".
  std::string IntegerSpan() const {
    return std::to_string(static_cast<long long>(lo)) + ".." + std::to_string(static_cast<long long>(hi));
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

/// An enumeration member, as a row holds it: its value as an index into the row's choices.
template <class Owner>
struct ParamEnum {
  int (*get)(const Owner&);
  void (*set)(Owner&, int);
};

template <class T>
struct ParamMemberTraits;
template <class O, class M>
struct ParamMemberTraits<M O::*> {
  using Owner = O;
  using Type = M;
};

/// The enumeration member @p m as a row's member: EnumOf<&BiasFilterParams::axes>(). Its values
/// are the row's choices, in the enumeration's order.
template <auto m>
ParamEnum<typename ParamMemberTraits<decltype(m)>::Owner> EnumOf() {
  using O = typename ParamMemberTraits<decltype(m)>::Owner;
  using E = typename ParamMemberTraits<decltype(m)>::Type;
  return {[](const O& o) { return static_cast<int>(o.*m); },
          [](O& o, int v) { o.*m = static_cast<E>(v); }};
}

/// Whether T is a std::optional (the override rows' members).
template <class T>
struct IsOptionalParam : std::false_type {};
template <class T>
struct IsOptionalParam<std::optional<T>> : std::true_type {};

/// One key of the family whose values live in an @p Owner. A std::optional member is an override:
/// empty means "the preset's value" (or, for seed-like keys, "the value given elsewhere").
template <class Owner, class Preset = NoPreset>
struct Param {
  using Member =
      std::variant<double Owner::*, std::optional<double> Owner::*, bool Owner::*,
                   std::string Owner::*, std::uint64_t Owner::*, std::optional<std::uint64_t> Owner::*,
                   int Owner::*, Vector2d Owner::*, std::optional<Vector2d> Owner::*,
                   Eigen::VectorXd Owner::*, ParamEnum<Owner>>;

  const char* key;     ///< the name under the family's block, "velocity_time_constant_s"
  Member member;       ///< where the value lives
  const char* unit;    ///< "s", "1/s^2", "" for none
  ParamRange range;    ///< numbers: the interval (vectors: of each entry); strings, enumerations: the choices; bools: unused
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

/// The row of @p table for @p key. @throws std::out_of_range when it has none (a programming
/// error: tables are fixed).
template <class Owner, class Preset>
const Param<Owner, Preset>& ParamRow(const ParamTable<Owner, Preset>& table, const std::string& key) {
  for (const auto& row : table) {
    if (key == row.key) return row;
  }
  throw std::out_of_range("no parameter row '" + key + "'");
}

/// A vector's entries as text: "[1, 0, 1]".
template <class V>
std::string ParamVectorText(const V& v) {
  std::string text = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) text += (i ? ", " : "") + FormatNumber(v(i));
  return text + "]";
}

/// What is wrong with one value in @p range: the entry it names (empty, or "[i]" for a vector's
/// entry) and the problem ("must be ..., got x").
struct ParamIssue {
  std::string entry;
  std::string problem;
};

/// What is wrong with @p row's value in @p owner, or empty when it is in range (an empty override
/// always is).
template <class Owner, class Preset>
std::optional<ParamIssue> ParamProblem(const Param<Owner, Preset>& row, const Owner& owner) {
  const ParamRange& range = row.range;
  const auto number = [&](double v) -> std::optional<ParamIssue> {
    if (range.Contains(v)) return std::nullopt;
    return ParamIssue{"", range.Rule() + ", got " + FormatNumber(v)};
  };
  const auto vector = [&](const auto& v) -> std::optional<ParamIssue> {
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      if (range.Contains(v(i))) continue;
      if (!range.violation.empty()) {
        return ParamIssue{"", range.violation + " (every entry " + range.Rule() + "), got " +
                                  ParamVectorText(v)};
      }
      return ParamIssue{"[" + std::to_string(i) + "]", range.Rule() + ", got " + FormatNumber(v(i))};
    }
    return std::nullopt;
  };
  if (const auto* e = std::get_if<ParamEnum<Owner>>(&row.member)) {
    const int i = e->get(owner);
    if (i >= 0 && static_cast<size_t>(i) < range.choices.size()) return std::nullopt;
    return ParamIssue{"", range.Rule() + ", got value " + std::to_string(i)};
  }
  return std::visit(
      [&](auto m) -> std::optional<ParamIssue> {
        if constexpr (std::is_same_v<decltype(m), ParamEnum<Owner>>) {
          return std::nullopt;  // handled above
        } else {
          const auto& v = owner.*m;
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, double>) {
            return number(v);
          } else if constexpr (std::is_same_v<T, std::optional<double>>) {
            return v ? number(*v) : std::nullopt;
          } else if constexpr (std::is_same_v<T, std::uint64_t> || std::is_same_v<T, int>) {
            return number(static_cast<double>(v));
          } else if constexpr (std::is_same_v<T, std::optional<std::uint64_t>>) {
            return v ? number(static_cast<double>(*v)) : std::nullopt;
          } else if constexpr (std::is_same_v<T, Vector2d> || std::is_same_v<T, Eigen::VectorXd>) {
            return vector(v);
          } else if constexpr (std::is_same_v<T, std::optional<Vector2d>>) {
            return v ? vector(*v) : std::nullopt;
          } else if constexpr (std::is_same_v<T, std::string>) {
            if (range.Contains(v)) return std::nullopt;
            return ParamIssue{"", range.Rule() + ", got '" + v + "'"};
          } else {
            return std::nullopt;  // bool: both values are fine
          }
        }
      },
      row.member);
}

/// The first row of @p table whose value in @p owner is out of range, as
/// ("<prefix>.<key>[entry]", problem); empty when all are fine.
template <class Owner, class Preset>
std::optional<std::pair<std::string, std::string>> FirstInvalidParam(
    const ParamTable<Owner, Preset>& table, const Owner& owner, const std::string& prefix) {
  for (const auto& row : table) {
    if (auto issue = ParamProblem(row, owner)) {
      return {{(prefix.empty() ? "" : prefix + ".") + row.key + issue->entry, issue->problem}};
    }
  }
  return std::nullopt;
}

/// Throws std::invalid_argument("<prefix>.<key> <problem>") for the first row of @p table out of
/// range in @p owner: the form of a core struct's Validate, whose message starts with the
/// parameter's scenario key.
template <class Owner, class Preset>
void ThrowIfInvalidParam(const ParamTable<Owner, Preset>& table, const Owner& owner,
                         const std::string& prefix) {
  if (const auto bad = FirstInvalidParam(table, owner, prefix)) {
    throw std::invalid_argument(bad->first + " " + bad->second);
  }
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
/// as they are, integers in decimal, vectors as "[a, b]" (the member types a row may point to,
/// optionals and enumerations aside).
template <class T>
std::string ParamValueText(const T& v) {
  if constexpr (std::is_same_v<T, double>) {
    return FormatNumber(v);
  } else if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else if constexpr (std::is_same_v<T, std::string>) {
    return v;
  } else if constexpr (std::is_same_v<T, Vector2d> || std::is_same_v<T, Eigen::VectorXd>) {
    return ParamVectorText(v);
  } else {
    static_assert(std::is_same_v<T, std::uint64_t> || std::is_same_v<T, int>, "a new row type");
    return std::to_string(v);
  }
}

/// @p row's value in @p owner as text (ParamValueText; an enumeration by its name); empty for an
/// empty override.
template <class Owner, class Preset>
std::string ParamText(const Param<Owner, Preset>& row, const Owner& owner) {
  if (const auto* e = std::get_if<ParamEnum<Owner>>(&row.member)) {
    const int i = e->get(owner);
    return i >= 0 && static_cast<size_t>(i) < row.range.choices.size()
               ? row.range.choices[static_cast<size_t>(i)]
               : std::to_string(i);
  }
  return std::visit(
      [&](auto m) -> std::string {
        if constexpr (std::is_same_v<decltype(m), ParamEnum<Owner>>) {
          return {};  // handled above
        } else {
          const auto& v = owner.*m;
          using T = std::decay_t<decltype(v)>;
          if constexpr (!IsOptionalParam<T>::value) {
            return ParamValueText(v);
          } else {
            return v ? ParamValueText(*v) : std::string();
          }
        }
      },
      row.member);
}

/// The default of @p row as text: the in-class initialiser of its member ("0.002", "true",
/// "report-quad", "[1, 1, 1]"), or "(preset)" / "(unset)" for an empty override.
/// A default-constructed @p Owner, made once. Kept out of line on purpose: the tables' member
/// pointers are runtime values, and a local Owner lets GCC's flow analysis pair every alternative
/// of Param::Member with this Owner, then warn (-Warray-bounds, -Wmaybe-uninitialized) about
/// members of other types that the Owner does not have and no row ever reaches.
template <class Owner>
[[gnu::noinline]] const Owner& DefaultParams() {
  static const Owner defaults{};
  return defaults;
}

template <class Owner, class Preset>
std::string ParamDefaultText(const Param<Owner, Preset>& row) {
  const Owner& defaults = DefaultParams<Owner>();
  const std::string text = ParamText(row, defaults);
  const bool empty_override = std::visit(
      [&](auto m) {
        if constexpr (std::is_same_v<decltype(m), ParamEnum<Owner>>) {
          return false;
        } else {
          using T = std::decay_t<decltype(defaults.*m)>;
          if constexpr (IsOptionalParam<T>::value) {
            return !(defaults.*m).has_value();
          } else {
            return false;
          }
        }
      },
      row.member);
  if (empty_override) return row.preset_field ? "(preset)" : "(unset)";
  return text;
}

/// @p row's range as text for a reference page: "(0, 80]", ">= 0", "1..1000000", "a, b", "any".
template <class Owner, class Preset>
std::string ParamRangeText(const Param<Owner, Preset>& row) {
  const ParamRange& r = row.range;
  if (std::holds_alternative<bool Owner::*>(row.member)) return "true, false";
  if (!r.choices.empty()) {
    std::string list;
    for (const std::string& c : r.choices) list += (list.empty() ? "" : ", ") + c;
    return list;
  }
  if (std::holds_alternative<std::string Owner::*>(row.member)) return "any text";
  std::string text;
  if (r.integer && std::isfinite(r.lo) && std::isfinite(r.hi)) {
    text = r.IntegerSpan();
  } else if (std::isinf(r.lo) && std::isinf(r.hi)) {
    text = "any";
  } else if (std::isinf(r.hi)) {
    text = std::string(r.lo_open ? "> " : ">= ") + FormatNumber(r.lo);
  } else if (std::isinf(r.lo)) {
    text = std::string(r.hi_open ? "< " : "<= ") + FormatNumber(r.hi);
  } else {
    text = std::string(r.lo_open ? "(" : "[") + FormatNumber(r.lo) + ", " + FormatNumber(r.hi) +
           (r.hi_open ? ")" : "]");
  }
  const bool vector = std::holds_alternative<Vector2d Owner::*>(row.member) ||
                      std::holds_alternative<std::optional<Vector2d> Owner::*>(row.member) ||
                      std::holds_alternative<Eigen::VectorXd Owner::*>(row.member);
  return vector ? "each entry " + text : text;
}

}  // namespace formsim
