#pragma once
/// @file
/// Test support for the MuJoCo plant: a fixture that fails on any MuJoCo warning, and paths.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "test_util.hpp"  // ModelsDir

namespace formsim::testing {

/// Fails the test if MuJoCo reports a warning through mju_user_warning while it runs (plants also
/// turn the counters in mjData::warning into faults; this catches the rest, e.g. compiler
/// warnings).
class MujocoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Messages().clear();
    previous_ = mju_user_warning;
    mju_user_warning = &MujocoTest::OnWarning;
  }
  void TearDown() override {
    mju_user_warning = previous_;
    for (const std::string& m : Messages()) ADD_FAILURE() << "MuJoCo warning: " << m;
  }

 private:
  static std::vector<std::string>& Messages() {
    static std::vector<std::string> messages;
    return messages;
  }
  static void OnWarning(const char* message) { Messages().emplace_back(message); }
  void (*previous_)(const char*) = nullptr;
};

}  // namespace formsim::testing
