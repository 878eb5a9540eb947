# libFuzzer targets (clang only): -DFORMSIM_BUILD_FUZZ=ON in a build folder of its own, e.g.
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DFORMSIM_BUILD_FUZZ=ON -DFORMSIM_BUILD_TESTS=OFF
#   cmake --build build-fuzz --target scenario_loader_fuzz
# The top-level CMakeLists.txt instruments every library with -fsanitize=fuzzer-no-link plus
# ASan and UBSan when the option is on; this file adds the fuzzer's main.
add_executable(scenario_loader_fuzz scenario_loader_fuzz.cpp)
target_link_libraries(scenario_loader_fuzz PRIVATE formsim_io)
target_link_options(scenario_loader_fuzz PRIVATE -fsanitize=fuzzer)
# The study loader, the --set override parser and the airframe loader (parser_inputs.hpp).
foreach(target study_loader_fuzz override_fuzz airframe_loader_fuzz)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE formsim_io)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
