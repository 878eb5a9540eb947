# The inner loop of the quadrotor plant: pure (Eigen and the standard library), like the core.
add_library(formsim_flight
  airframe.cpp
  mixer.cpp
  attitude_controller.cpp
  inner_loop.cpp
  aero.cpp
)
# InnerLoopParams::Validate checks the gains with the ranges of the dynamic.* keys that override
# them (sim/dynamic_params.hpp: one table).
target_link_libraries(formsim_flight PUBLIC formsim_sim)
formsim_precompile(formsim_flight ${FORMSIM_PCH_CORE})
