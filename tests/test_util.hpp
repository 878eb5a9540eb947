#pragma once
// Helpers shared by formsim's tests.

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include <Eigen/Dense>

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

}  // namespace formsim::testing
