include(GoogleTest)

# One test binary per area; every TEST is registered with CTest by gtest_discover_tests, except
# the suites named in WHOLE_SUITES: each of those is one CTest test that runs the whole suite in
# one process, so that a run its tests share (a static cache) is flown once, not once a test.
# Reference decompositions shared by the tests (support/linalg_reference.hpp), compiled once.
add_library(formsim_test_support STATIC support/linalg_reference.cpp)
target_include_directories(formsim_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(formsim_test_support PUBLIC Eigen3::Eigen)

function(formsim_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;WHOLE_SUITES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} formsim_test_support GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    FORMSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FORMSIM_BINARY="$<TARGET_FILE:formsim>")
  # Build time (CI has 25 minutes on 2 cores): GoogleTest and Eigen's dense headers take about 4 s
  # to parse per file; every test program shares one precompiled copy, made for core_test. The
  # test files themselves are compiled at -O1 (the libraries they test keep the build type's
  # flags): about a quarter faster to compile, and no test's arithmetic changes with it (no
  # -ffast-math, no FMA contraction without -march). GCC's -Wmaybe-uninitialized at -O1 flags
  # Eigen's comma initialiser (a known false positive); the sanitizer stage checks the real thing.
  if(NOT FORMSIM_PCH)
  elseif(name STREQUAL "core_test")
    target_precompile_headers(${name} PRIVATE <gtest/gtest.h> <Eigen/Dense> <string> <vector>)
  else()
    target_precompile_headers(${name} REUSE_FROM core_test)
  endif()
  target_compile_options(${name} PRIVATE -O1 $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  set(whole "")
  foreach(suite IN LISTS ARG_WHOLE_SUITES)
    add_test(NAME ${name}.${suite} COMMAND ${name} --gtest_filter=${suite}.*)
    set_tests_properties(${name}.${suite} PROPERTIES TIMEOUT 900)
    list(APPEND whole "${suite}.*")
  endforeach()
  list(JOIN whole ":" excluded)  # gtest's filter: "*-A.*:B.*" is everything but suites A and B
  gtest_discover_tests(${name} TEST_FILTER "*-${excluded}" DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

formsim_add_test(core_test
  SOURCES core/graph_test.cpp core/formation_test.cpp core/consensus_test.cpp
          core/bias_filter_test.cpp core/engagement_test.cpp core/separation_test.cpp
          core/contact_intervals_test.cpp
          core/bias_profile_test.cpp core/team_test.cpp core/generators_test.cpp
          core/half_plane_qp_test.cpp core/safety_filter_test.cpp core/team_safety_test.cpp
          core/format_test.cpp core/axis_ticks_test.cpp
          core/network_test.cpp core/wind_test.cpp core/normal_generator_test.cpp
          core/rigidity_test.cpp core/formation_laws_test.cpp core/reference_motion_test.cpp
  LIBS formsim_core)

formsim_add_test(sim_test
  SOURCES sim/simulation_test.cpp sim/report_regression_test.cpp sim/comparison_test.cpp
          sim/param_table_test.cpp
          plants/lagged_plant_test.cpp plants/kinematic_plant_test.cpp sim/worker_pool_test.cpp
  LIBS formsim_sim)
# Run by sim_test under `taskset` (util-linux): the CPU counts a process with that mask sees.
add_executable(cpu_count_probe sim/cpu_count_probe.cpp)
target_link_libraries(cpu_count_probe PRIVATE formsim_sim)
target_compile_definitions(sim_test PRIVATE FORMSIM_CPU_COUNT_PROBE="$<TARGET_FILE:cpu_count_probe>")
add_dependencies(sim_test cpu_count_probe)

formsim_add_test(io_test
  SOURCES io/scenario_loader_test.cpp io/dynamic_keys_test.cpp io/safety_keys_test.cpp io/outputs_test.cpp
          io/child_process_test.cpp io/airframe_loader_test.cpp io/study_loader_test.cpp
          io/step_allocations_test.cpp io/scenario_tables_test.cpp
  LIBS formsim_io)

formsim_add_test(cli_test
  SOURCES cli/cli_test.cpp cli/sweep_test.cpp
          cli/sweep_progress_test.cpp ${PROJECT_SOURCE_DIR}/src/cli/sweep_progress.cpp
  LIBS formsim_io)
add_dependencies(cli_test formsim)
# Whether the formsim program links its libraries statically (the top-level CMakeLists.txt).
target_compile_definitions(cli_test PRIVATE FORMSIM_STATIC_DEPS=$<BOOL:${FORMSIM_STATIC_DEPS}>)

formsim_add_test(plot_test SOURCES app/plot_test.cpp LIBS formsim_app formsim_png)
add_dependencies(plot_test formsim)  # one test plots real runs of the binary

# The quadrotor inner loop (pure) and the MuJoCo plant (real physics, no mocks).
formsim_add_test(flight_test
  SOURCES flight/airframe_test.cpp flight/mixer_test.cpp flight/attitude_controller_test.cpp
          flight/inner_loop_test.cpp flight/aero_test.cpp
  LIBS formsim_flight)

formsim_add_test(mujoco_test
  SOURCES model/scene_xml_test.cpp mujoco/rotor_test.cpp
          mujoco/dynamic_plant_test.cpp mujoco/report_scenario_test.cpp mujoco/determinism_test.cpp
          mujoco/export_model_test.cpp mujoco/sharded_plant_test.cpp
          mujoco/physics_test.cpp mujoco/safety_lag_test.cpp mujoco/mj_vehicle_test.cpp
          mujoco/air_effects_test.cpp
          mujoco/wind_plant_test.cpp
          mujoco/mjcf_import_test.cpp
  LIBS formsim_mujoco formsim_io formsim_app  # app: the scenario-level runs build their plant there
  WHOLE_SUITES ReportScenarioTest)  # five tests of the same three 400 s runs
add_dependencies(mujoco_test formsim)  # the export-model test runs the binary

formsim_add_test(compare_test SOURCES app/compare_test.cpp LIBS formsim_app)

formsim_add_test(app_test SOURCES app/track_test.cpp app/video_recorder_test.cpp LIBS formsim_app)

# The layers (tests/architecture/layers_test.py says which): no include or link runs up one, the
# includes have no cycle, and plants, mujoco and render reach no scenario header; it prints each
# offence as file:line.
add_test(NAME architecture.layers
         COMMAND /usr/bin/python3 -B ${CMAKE_CURRENT_SOURCE_DIR}/architecture/layers_test.py
                 ${PROJECT_SOURCE_DIR})

# Reliability: the real formsim binary against bad inputs, interruptions and faults.
formsim_add_test(reliability_cli_test
  SOURCES cli/bad_inputs_test.cpp cli/run_outputs_test.cpp cli/interrupt_test.cpp
          cli/fault_test.cpp cli/disk_full_test.cpp cli/airframe_run_test.cpp
  LIBS formsim_io)
add_dependencies(reliability_cli_test formsim)

# Reliability through the app layer: output properties over generated teams, and runs forced
# to diverge on every plant.
formsim_add_test(reliability_app_test
  SOURCES app/run_outputs_property_test.cpp app/divergence_test.cpp
  LIBS formsim_app)

# The filter's covariance over a million steps.
formsim_add_test(filter_health_test
  SOURCES core/bias_filter_health_test.cpp
  LIBS formsim_core)

# Inputs that once broke the scenario loader, found by tests/fuzz (see tests/fuzz/README.md).
formsim_add_test(fuzz_regression_test
  SOURCES fuzz/regressions_test.cpp
  LIBS formsim_io)

# Off-screen rendering and video: real OSMesa, MuJoCo, ffmpeg and ffprobe, no mocks.
# llvmpipe starts one thread per core: two here, which the 2-core CI machine can take.
formsim_add_test(render_test
  SOURCES render/team_renderer_test.cpp render/video_cli_test.cpp render/bitmap_font_test.cpp
          render/ffmpeg_encoder_test.cpp render/yuv_test.cpp render/overlays_test.cpp
          render/team_scene_test.cpp render/overlay_layout_test.cpp
  LIBS formsim_render)
add_dependencies(render_test formsim)

# The scenario library: every file in scenarios/ on the kinematic plant, four on the
# dynamic plant (the 3000-vehicle ring for 0.2 s); the safety filter's files on the
# kinematic, lagged and dynamic plants (about 8 s of CPU for the two MuJoCo runs).
formsim_add_test(scenario_library_test
  SOURCES app/scenario_library_test.cpp app/safety_scenarios_test.cpp app/network_run_test.cpp
          app/formation_laws_scenarios_test.cpp app/wind_run_test.cpp
  LIBS formsim_app)

# The figures' Python package (scripts/formsim_plots), run by Debian's interpreter as formsim
# runs it; -B: no __pycache__ in the source tree.
foreach(module cli figure summary study separation)
  add_test(NAME formsim_plots.${module}
           COMMAND /usr/bin/python3 -B ${CMAKE_CURRENT_SOURCE_DIR}/scripts/formsim_plots/${module}_test.py)
endforeach()

# The Python API: the pytest suite in tests/python and the examples in
# examples/python, run by Debian's interpreter against the module in <build>/python.
if(FORMSIM_BUILD_PYTHON)
  set(_formsim_py_env
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
    "FORMSIM_BINARY=$<TARGET_FILE:formsim>"
    "MPLBACKEND=Agg")
  add_test(NAME python.pytest
           COMMAND ${FORMSIM_PYTHON_EXECUTABLE} -B -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES ENVIRONMENT "${_formsim_py_env}" TIMEOUT 300)
  # Arguments: the gain study writes its figure into the build folder, not a new temp folder.
  set(_args_report "")
  set(_args_saturated_consensus "")
  set(_args_gain_study "${CMAKE_CURRENT_BINARY_DIR}/python-examples")
  foreach(example report saturated_consensus gain_study)
    add_test(NAME python.example.${example}
             COMMAND ${FORMSIM_PYTHON_EXECUTABLE} -B
                     ${PROJECT_SOURCE_DIR}/examples/python/${example}.py ${_args_${example}})
    set_tests_properties(python.example.${example} PROPERTIES ENVIRONMENT "${_formsim_py_env}" TIMEOUT 120)
  endforeach()
endif()

# Studies on the cluster tools: formsim sweep as a 3-task job array on a real
# single-node Slurm started on localhost, and on GNU parallel, each equal to a local sweep.
# 77: skipped, with the reason (no root for the daemons, a package missing); .ci/run sets
# FORMSIM_REQUIRE_SLURM=1, which makes a skip a failure. The script's own wait (120 s) ends
# before CTest's timeout, so that it always stops the cluster it started.
foreach(mode slurm parallel)
  add_test(NAME cluster_sweep.${mode}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/cluster_sweep_test.sh ${mode}
                   $<TARGET_FILE:formsim> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/cluster_sweep.${mode})
  set_tests_properties(cluster_sweep.${mode} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()

# `cmake --install` into a prefix that is then moved: the installed program and Python package
# read the installed models/ and plot scripts, not this source tree, and fly both plants.
if(FORMSIM_BUILD_PYTHON)
  set(_formsim_python_dir "${FORMSIM_PYTHON_INSTALL_DIR}")
else()
  set(_formsim_python_dir "-")
endif()
add_test(NAME install.relocated
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/install_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${_formsim_python_dir})
set_tests_properties(install.relocated PROPERTIES TIMEOUT 300)

# docs/cli.md embeds the program's --help texts; a help change without regenerating the page
# (/usr/bin/python3 scripts/gen-cli-docs.py) fails here, with the diff.
add_test(NAME docs.cli_help
         COMMAND /usr/bin/python3 -B ${PROJECT_SOURCE_DIR}/scripts/gen-cli-docs.py --check
                 --formsim $<TARGET_FILE:formsim> --doc ${PROJECT_SOURCE_DIR}/docs/cli.md)

# The soak (scripts/soak.py): random valid scenarios, each run's exit status, summary.json,
# timeseries.csv and leftover files checked. soak.formsim flies them with the formsim program on
# all three plants; soak.in_process with tests/soak/soak_run.cpp (the kinematic and lagged path of
# `formsim run`, from the sim and io libraries), which the sanitizer build also builds and runs.
# Fixed seeds: a failure names the seed and index that reproduce it.
# soak.check: the runner's own checks on run folders made by the test (no program needed).
add_test(NAME soak.check
         COMMAND /usr/bin/python3 -B ${CMAKE_CURRENT_SOURCE_DIR}/scripts/soak_check_test.py)
add_executable(soak_run soak/soak_run.cpp)
target_link_libraries(soak_run PRIVATE formsim_io)
target_compile_definitions(soak_run PRIVATE FORMSIM_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
add_test(NAME soak.formsim
         COMMAND /usr/bin/python3 -B ${PROJECT_SOURCE_DIR}/scripts/soak.py
                 --formsim $<TARGET_FILE:formsim> --count 300 --seed 1 --jobs 2 --timeout 120)
add_test(NAME soak.in_process
         COMMAND /usr/bin/python3 -B ${PROJECT_SOURCE_DIR}/scripts/soak.py
                 --runner $<TARGET_FILE:soak_run> --plants kinematic,lagged
                 --count 300 --seed 2 --jobs 2 --timeout 120)
set_tests_properties(soak.formsim soak.in_process PROPERTIES TIMEOUT 600)
# -DFORMSIM_SOAK_CI=OFF leaves them out (ctest then lists them as not run, never as passed).
option(FORMSIM_SOAK_CI "Run the soak tests (soak.formsim, soak.in_process) in ctest" ON)
if(NOT FORMSIM_SOAK_CI)
  set_tests_properties(soak.formsim soak.in_process PROPERTIES DISABLED TRUE)
endif()
# The scenario-key reference page is the program's own output (formsim keys --markdown).
add_test(NAME docs.scenario_keys
  COMMAND ${CMAKE_COMMAND} -DFORMSIM=$<TARGET_FILE:formsim>
          -DDOC=${PROJECT_SOURCE_DIR}/docs/scenario-keys.md
          -P ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_scenario_keys.cmake)
