# Benchmarks (not tests): run them by hand on an idle machine, e.g.
#   build/bench/dynamic_bench --benchmark_min_time=2
add_executable(dynamic_bench dynamic_bench.cpp)
target_link_libraries(dynamic_bench PRIVATE formsim_app benchmark::benchmark)  # BM_RunShare: RunScenario
target_compile_definitions(dynamic_bench PRIVATE FORMSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The kinematic plant's cost per vehicle-step on rings of 3 to 3000 vehicles, e.g.
#   build/bench/kinematic_bench --benchmark_min_time=1
add_executable(kinematic_bench kinematic_bench.cpp)
target_link_libraries(kinematic_bench PRIVATE formsim_io benchmark::benchmark)

# Video pipeline against bare mjr_render + mjr_readPixels:
#   build/bench/render_bench --benchmark_min_time=5
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE formsim_render benchmark::benchmark)
target_compile_definitions(render_bench PRIVATE FORMSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The safety filter's cost per vehicle-step for 30 to 3000 vehicles, against the consensus command
# (the safety filter):
#   build/bench/safety_bench --benchmark_min_time=1
add_executable(safety_bench safety_bench.cpp)
target_link_libraries(safety_bench PRIVATE formsim_core benchmark::benchmark)

# WriteShortest against std::to_chars over the report run's timeseries numbers:
#   build/bench/format_bench --benchmark_min_time=2
add_executable(format_bench format_bench.cpp)
target_link_libraries(format_bench PRIVATE formsim_io benchmark::benchmark)
