// libFuzzer target over the --set override parser (one KEY=VALUE a line, on the built-in scenario). Built with
// -DFORMSIM_BUILD_FUZZ=ON (clang only); scripts/ci-extra.sh runs it for a bounded time. The
// contract it checks is CheckOverrideInput in parser_inputs.hpp; see tests/fuzz/README.md.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "parser_inputs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::string defect = formsim::fuzz::CheckOverrideInput(input);
  if (!defect.empty()) {
    std::fprintf(stderr, "override_fuzz: %s\n", defect.c_str());
    std::abort();  // libFuzzer saves the input as crash-<sha1>
  }
  return 0;
}
