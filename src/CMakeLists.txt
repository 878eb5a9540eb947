# Libraries, from the pure core outwards. A folder's library may depend only on those above it.

# Pure core: Eigen and the standard library only.
add_library(formsim_core
  core/graph.cpp
  core/formation.cpp
  core/consensus.cpp
  core/bias_filter.cpp
  core/engagement.cpp
  core/bias_profile.cpp
  core/position_sensor.cpp
  core/separation.cpp
  core/contact_intervals.cpp
  core/network.cpp
  core/team.cpp
  core/format.cpp
  core/axis_ticks.cpp
  core/generators.cpp
  core/safety_filter.cpp
  core/normal_generator.cpp
  core/wind.cpp
  core/rigidity.cpp
  core/formation_laws.cpp
  core/reference_motion.cpp
  core/law_stage.cpp
)
target_include_directories(formsim_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(formsim_core PUBLIC Eigen3::Eigen)
formsim_precompile(formsim_core ${FORMSIM_PCH_CORE})
target_compile_options(formsim_core PRIVATE ${FORMSIM_LTO_OBJECTS})  # FORMSIM_LTO, top level
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC's vectorizer packed the covariance prediction's products into pairs through the stack and
  # read them back across two stores, which stalls the loads (perf annotate: a third of
  # PredictCovariance's samples on one). Eigen's own SSE code in the file does not depend on it.
  # The option does not hold in a file that takes the precompiled header (GCC keeps the header's).
  set_source_files_properties(core/bias_filter.cpp PROPERTIES COMPILE_OPTIONS -fno-tree-vectorize
                              SKIP_PRECOMPILE_HEADERS ON)
endif()

# Plants without physics engines, the scenario and the simulation loop: still pure.
add_library(formsim_sim
  plants/kinematic_plant.cpp
  plants/lagged_plant.cpp
  sim/scenario.cpp
  sim/dynamic_params.cpp
  sim/safety_params.cpp
  sim/lagged_params.cpp
  sim/wind_params.cpp
  sim/simulation.cpp
  sim/run_statistics.cpp
  sim/trajectory_recorder.cpp
  sim/comparison.cpp
  sim/inertia_budget.cpp
  sim/worker_pool.cpp
)
target_link_libraries(formsim_sim PUBLIC formsim_core formsim_flight Threads::Threads)
formsim_precompile(formsim_sim ${FORMSIM_PCH_CORE})
# The scenario loader's inputs reach here (FORMSIM_BUILD_FUZZ: libFuzzer's coverage, top level).
target_compile_options(formsim_sim PRIVATE ${FORMSIM_FUZZ_COVERAGE} ${FORMSIM_LTO_OBJECTS})

add_subdirectory(flight)
add_subdirectory(model)
add_subdirectory(io)
add_subdirectory(mujoco)
add_subdirectory(render)
add_subdirectory(app)
add_subdirectory(cli)
