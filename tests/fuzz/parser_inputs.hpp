#pragma once
/// @file
/// What one fuzz input to the study loader, the `--set` override parser and the airframe loader
/// must do, shared by their libFuzzer targets and the regression test (scenario_input.hpp holds
/// the scenario loader's).
///
/// The contract, for each: the parser returns its result or throws its documented error with a
/// one-line, non-empty message (ScenarioLoadError for studies and overrides, std::invalid_argument
/// for airframes); what it returns holds together (below). Anything else (another exception, a
/// crash, a sanitizer report, an input that takes more than 10 s) is a defect.

#include <cmath>
#include <exception>
#include <sstream>
#include <stdexcept>
#include <string>
#include <typeinfo>
#include <vector>

#include "formsim/io/airframe_loader.hpp"
#include "formsim/io/scenario_loader.hpp"
#include "formsim/io/study_loader.hpp"

namespace formsim::fuzz {

/// "" for a one-line, non-empty message; else the defect.
inline std::string CheckMessage(const std::string& message) {
  if (message.empty()) return "an error with an empty message";
  if (message.find('\n') != std::string::npos) return "multi-line message: " + message;
  return "";
}

/// Runs @p parse (which returns the parser's result) and checks the outcome: its documented error
/// @p Documented must carry a one-line message (CheckMessage()); on success, @p check(result)
/// returns the defect it finds in what was returned, or "". Any other exception, from either, is a
/// defect. @p documented_name names @p Documented in that defect's text.
template <typename Documented, typename Parse, typename Check>
std::string CheckParser(const char* documented_name, Parse&& parse, Check&& check) {
  try {
    decltype(parse()) result;
    try {
      result = parse();
    } catch (const Documented& e) {
      return CheckMessage(e.what());
    }
    return check(result);
  } catch (const std::exception& e) {
    return std::string("exception other than ") + documented_name + " escaped: " +
           typeid(e).name() + ": " + e.what();
  } catch (...) {
    return "a non-standard exception escaped";
  }
}

/// A study file's text, read as the file studies/fuzz-study.yaml (its relative scenario paths
/// resolve as the shipped studies' do when the fuzzer runs from the source tree, as ci-extra.sh
/// runs it). A study it returns counts at most kMaxStudyRuns runs, and one of up to
/// 1000 runs expands to exactly that many, each with one cell per swept key.
inline std::string CheckStudyInput(const std::string& input) {
  return CheckParser<ScenarioLoadError>(
      "ScenarioLoadError",
      [&] {
        return LoadStudyText(input, "studies/fuzz-study.yaml", {"kinematic", "lagged", "dynamic"});
      },
      [](const Study& study) -> std::string {
        const long count = StudyRunCount(study);
        if (count < 1 || count > kMaxStudyRuns) {
          return "a study of " + std::to_string(count) + " runs was accepted";
        }
        if (count > 1000) return "";
        const std::vector<StudyRun> runs = ExpandStudy(study);
        if (static_cast<long>(runs.size()) != count) {
          return "ExpandStudy gave " + std::to_string(runs.size()) + " runs, StudyRunCount " +
                 std::to_string(count);
        }
        const size_t keys = SweptKeys(study).size();
        for (const StudyRun& run : runs) {
          if (run.cells.size() != keys) {
            return "run " + run.run_id + " has " + std::to_string(run.cells.size()) +
                   " cells for " + std::to_string(keys) + " swept keys";
          }
        }
        return "";
      });
}

/// One `KEY=VALUE` override per line, applied to the built-in scenario as `formsim run --set`
/// applies them. A scenario it returns reads back unchanged from ScenarioToYaml.
inline std::string CheckOverrideInput(const std::string& input) {
  std::vector<std::string> overrides;
  std::istringstream lines(input);
  for (std::string line; std::getline(lines, line);) overrides.push_back(line);
  return CheckParser<ScenarioLoadError>(
      "ScenarioLoadError", [&] { return LoadBuiltInScenario(overrides); },
      [](const Scenario& scenario) -> std::string {
        const std::string resolved = ScenarioToYaml(scenario);
        if (ScenarioToYaml(LoadScenarioText(resolved, "resolved.yaml")) != resolved) {
          return "the resolved scenario does not read back the same:\n" + resolved;
        }
        return "";
      });
}

/// An airframe file's text. An airframe it returns has a finite, positive rotor span.
inline std::string CheckAirframeInput(const std::string& input) {
  return CheckParser<std::invalid_argument>(
      "std::invalid_argument", [&] { return ParseAirframe(input, "fuzz", "fuzz-airframe.yaml"); },
      [](const Airframe& airframe) -> std::string {
        const double span_m = airframe.span_m();
        if (!std::isfinite(span_m) || span_m <= 0.0) {
          return "an airframe with span " + std::to_string(span_m) + " m was accepted";
        }
        return "";
      });
}

}  // namespace formsim::fuzz
