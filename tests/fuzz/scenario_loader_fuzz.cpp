// libFuzzer target over the scenario parser and validator. Built with
// -DFORMSIM_BUILD_FUZZ=ON (clang only); scripts/ci-extra.sh runs it for a bounded time on a
// seed corpus made from scenarios/*.yaml. See tests/fuzz/README.md.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "scenario_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::string defect = formsim::fuzz::CheckScenarioInput(input);
  if (!defect.empty()) {
    std::fprintf(stderr, "scenario_loader_fuzz: %s\n", defect.c_str());
    std::abort();  // libFuzzer saves the input as crash-<sha1>
  }
  return 0;
}
