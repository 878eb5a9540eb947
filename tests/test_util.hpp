#pragma once
// Helpers shared by formsim's tests.

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <variant>

#include <Eigen/Dense>

#include "formsim/core/format.hpp"
#include "formsim/core/param_table.hpp"

namespace formsim::testing {

/// The source tree's models/ folder (airframes, palette).
inline std::string ModelsDir() { return std::string(FORMSIM_SOURCE_DIR) + "/models"; }

/// Passes when every entry of @p actual is within @p tolerance of @p expected; otherwise prints
/// expected, actual and their difference.
template <typename A, typename B>
::testing::AssertionResult MatricesNear(const Eigen::MatrixBase<A>& expected,
                                        const Eigen::MatrixBase<B>& actual, double tolerance) {
  if (expected.rows() != actual.rows() || expected.cols() != actual.cols()) {
    return ::testing::AssertionFailure()
           << "size differs: expected " << expected.rows() << "x" << expected.cols() << ", got "
           << actual.rows() << "x" << actual.cols();
  }
  const double worst = (expected - actual).cwiseAbs().maxCoeff();
  if (worst <= tolerance) return ::testing::AssertionSuccess();
  std::ostringstream msg;
  msg << "largest difference " << worst << " > tolerance " << tolerance << "\nexpected:\n"
      << expected << "\nactual:\n"
      << actual << "\ndifference:\n"
      << (actual - expected);
  return ::testing::AssertionFailure() << msg.str();
}

/// The value of a parameter-table row's member in @p owner as text: as ParamValueText writes
/// it, "(empty)" for an empty optional.
template <class Row, class Owner>
std::string ParamMemberText(const Row& row, const Owner& owner) {
  const std::string text = ParamText(row, owner);
  const bool is_string = std::holds_alternative<std::string Owner::*>(row.member);
  return text.empty() && !is_string ? "(empty)" : text;
}

/// Passes when docs/scenarios.md has a line starting with @p row_prefix (the last one counts) that names
/// every key of @p table in backquotes; @p block names the block in the messages.
template <class Table>
::testing::AssertionResult ReadmeRowNamesEveryKey(const std::string& row_prefix,
                                                  const Table& table, const std::string& block) {
  std::ifstream in(std::string(FORMSIM_SOURCE_DIR) + "/docs/scenarios.md");
  if (!in) return ::testing::AssertionFailure() << "cannot read docs/scenarios.md";
  std::string row;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(row_prefix, 0) == 0) row = line;
  }
  if (row.empty()) {
    return ::testing::AssertionFailure()
           << "the block table of docs/scenarios.md has no `" << block << "` row";
  }
  for (const auto& p : table) {
    if (row.find(std::string("`") + p.key + "`") == std::string::npos) {
      return ::testing::AssertionFailure()
             << "docs/scenarios.md's `" << block << "` row does not name `" << p.key << "`";
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace formsim::testing
