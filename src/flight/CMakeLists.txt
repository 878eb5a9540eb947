# The inner loop of the quadrotor plant: pure (Eigen and the standard library), like the core, and
# beside it: it knows no scenario key (sim's dynamic.* table takes its ranges from flight's).
add_library(formsim_flight
  airframe.cpp
  mixer.cpp
  attitude_controller.cpp
  inner_loop.cpp
  aero.cpp
)
target_link_libraries(formsim_flight PUBLIC formsim_core)
formsim_precompile(formsim_flight ${FORMSIM_PCH_CORE})
