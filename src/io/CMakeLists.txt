add_library(formsim_io
  atomic_file.cpp
  yaml_reader.cpp
  scenario_loader.cpp
  dynamic_keys.cpp
  scenario_writer.cpp
  scenario_keys.cpp
  timeseries_recorder.cpp
  summary.cpp
  child_process.cpp
  airframe_loader.cpp
  palette_loader.cpp
  study_loader.cpp
  study_output.cpp
)
target_link_libraries(formsim_io PUBLIC formsim_sim formsim_flight formsim_model formsim_yaml_cpp nlohmann_json::nlohmann_json)
formsim_precompile(formsim_io ${FORMSIM_PCH_IO})
# FORMSIM_BUILD_FUZZ: libFuzzer's coverage instrumentation (top-level CMakeLists.txt).
target_compile_options(formsim_io PRIVATE ${FORMSIM_FUZZ_COVERAGE} ${FORMSIM_LTO_OBJECTS})
