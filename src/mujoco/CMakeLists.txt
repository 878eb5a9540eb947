# The MuJoCo quadrotor plant (--plant dynamic): the compiled model, rotor physics, the plant.
add_library(formsim_mujoco
  mj_model.cpp
  quadrotor_team.cpp
  dynamic_plant.cpp
)
# formsim_io only for the scenario factories in dynamic_plant.cpp, which move to app next.
target_link_libraries(formsim_mujoco PUBLIC formsim_sim formsim_flight formsim_model mujoco::mujoco
  formsim_io)
