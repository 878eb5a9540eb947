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

template <typename F>
std::string UnexpectedException(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return std::string("exception escaped: ") + typeid(e).name() + ": " + e.what();
  } catch (...) {
    return "a non-standard exception escaped";
  }
  return "";
}

/// A study file's text, read as the file studies/fuzz-study.yaml (its relative scenario paths
/// resolve as the shipped studies' do when the fuzzer runs from the source tree, as ci-extra.sh
/// runs it). A study it returns counts at most kMaxStudyRuns runs, and one of up to
/// 1000 runs expands to exactly that many, each with one cell per swept key.
inline std::string CheckStudyInput(const std::string& input) {
  Study study;
  try {
    study = LoadStudyText(input, "studies/fuzz-study.yaml", {"kinematic", "lagged", "dynamic"});
  } catch (const ScenarioLoadError& e) {
    return CheckMessage(e.what());
  } catch (const std::exception& e) {
    return std::string("exception other than ScenarioLoadError escaped: ") + typeid(e).name() +
           ": " + e.what();
  } catch (...) {
    return "a non-standard exception escaped";
  }
  std::string defect;
  const std::string unexpected = UnexpectedException([&] {
    const long count = StudyRunCount(study);
    if (count < 1 || count > kMaxStudyRuns) {
      defect = "a study of " + std::to_string(count) + " runs was accepted";
      return;
    }
    if (count > 1000) return;
    const std::vector<StudyRun> runs = ExpandStudy(study);
    if (static_cast<long>(runs.size()) != count) {
      defect = "ExpandStudy gave " + std::to_string(runs.size()) + " runs, StudyRunCount " +
               std::to_string(count);
      return;
    }
    const size_t keys = SweptKeys(study).size();
    for (const StudyRun& run : runs) {
      if (run.cells.size() != keys) {
        defect = "run " + run.run_id + " has " + std::to_string(run.cells.size()) + " cells for " +
                 std::to_string(keys) + " swept keys";
        return;
      }
    }
  });
  return unexpected.empty() ? defect : unexpected;
}

/// One `KEY=VALUE` override per line, applied to the built-in scenario as `formsim run --set`
/// applies them. A scenario it returns reads back unchanged from ScenarioToYaml.
inline std::string CheckOverrideInput(const std::string& input) {
  std::vector<std::string> overrides;
  std::istringstream lines(input);
  for (std::string line; std::getline(lines, line);) overrides.push_back(line);
  Scenario scenario;
  try {
    scenario = LoadBuiltInScenario(overrides);
  } catch (const ScenarioLoadError& e) {
    return CheckMessage(e.what());
  } catch (const std::exception& e) {
    return std::string("exception other than ScenarioLoadError escaped: ") + typeid(e).name() +
           ": " + e.what();
  } catch (...) {
    return "a non-standard exception escaped";
  }
  std::string defect;
  const std::string unexpected = UnexpectedException([&] {
    const std::string resolved = ScenarioToYaml(scenario);
    if (ScenarioToYaml(LoadScenarioText(resolved, "resolved.yaml")) != resolved) {
      defect = "the resolved scenario does not read back the same:\n" + resolved;
    }
  });
  return unexpected.empty() ? defect : unexpected;
}

/// An airframe file's text. An airframe it returns has a finite, positive rotor span.
inline std::string CheckAirframeInput(const std::string& input) {
  try {
    const Airframe airframe = ParseAirframe(input, "fuzz", "fuzz-airframe.yaml");
    const double span_m = airframe.span_m();
    if (!std::isfinite(span_m) || span_m <= 0.0) {
      return "an airframe with span " + std::to_string(span_m) + " m was accepted";
    }
  } catch (const std::invalid_argument& e) {
    return CheckMessage(e.what());
  } catch (const std::exception& e) {
    return std::string("exception other than std::invalid_argument escaped: ") +
           typeid(e).name() + ": " + e.what();
  } catch (...) {
    return "a non-standard exception escaped";
  }
  return "";
}

}  // namespace formsim::fuzz
