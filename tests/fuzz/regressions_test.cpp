// Every input the fuzzers ever broke a parser with (tests/fuzz/regressions/) must now behave:
// load, or fail with a one-line error. A file's name says which parser it is for: "study-*" the
// study loader, "overrides-*" the --set override parser, "airframe-*" the airframe loader, any
// other the scenario loader.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fuzz/parser_inputs.hpp"
#include "fuzz/scenario_input.hpp"

namespace formsim::fuzz {
namespace {

namespace fs = std::filesystem;

TEST(FuzzRegressionTest, EveryRecordedInputBehaves) {
  const fs::path dir = fs::path(FORMSIM_SOURCE_DIR) / "tests" / "fuzz" / "regressions";
  ASSERT_TRUE(fs::is_directory(dir)) << dir;
  int checked = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().filename() == "README.md") continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    const std::string name = e.path().filename().string();
    auto starts = [&](const char* prefix) { return name.rfind(prefix, 0) == 0; };
    const std::string defect = starts("study-")       ? CheckStudyInput(text.str())
                               : starts("overrides-") ? CheckOverrideInput(text.str())
                               : starts("airframe-")  ? CheckAirframeInput(text.str())
                                                      : CheckScenarioInput(text.str());
    EXPECT_EQ(defect, "") << e.path();
    ++checked;
  }
  EXPECT_GT(checked, 0) << "no regression inputs in " << dir;
}

// The scenario files shipped in scenarios/ (the fuzzer's seeds) load as they are.
TEST(FuzzRegressionTest, ShippedScenariosLoad) {
  const fs::path dir = fs::path(FORMSIM_SOURCE_DIR) / "scenarios";
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    EXPECT_EQ(CheckScenarioInput(text.str()), "") << e.path();
    EXPECT_NO_THROW(LoadScenarioFile(e.path().string())) << e.path();
  }
}

// The fuzzers' seeds behave: the shipped studies and airframe files load, and each --set example
// of the seed corpus (ci-extra.sh takes them from the CLI tests) loads or fails with one line.
TEST(FuzzRegressionTest, StudyAndAirframeSeedsLoad) {
  int studies = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(fs::path(FORMSIM_SOURCE_DIR) / "studies")) {
    if (e.path().extension() != ".yaml") continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    EXPECT_EQ(CheckStudyInput(text.str()), "") << e.path();
    ++studies;
  }
  EXPECT_GT(studies, 0);
  int airframes = 0;
  for (const fs::directory_entry& e :
       fs::directory_iterator(fs::path(FORMSIM_SOURCE_DIR) / "models" / "airframes")) {
    if (e.path().extension() != ".yaml") continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    EXPECT_EQ(CheckAirframeInput(text.str()), "") << e.path();
    ++airframes;
  }
  EXPECT_GT(airframes, 0);
  EXPECT_EQ(CheckOverrideInput("controller.gain=0.05\ngraph={type: cycle}"), "");
  EXPECT_EQ(CheckOverrideInput("controller.gain=-1"), "");
}

}  // namespace
}  // namespace formsim::fuzz
