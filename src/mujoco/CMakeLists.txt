# The MuJoCo quadrotor plant (--plant dynamic): the compiled model, rotor physics, the plant.
add_library(formsim_mujoco
  mj_model.cpp
  quadrotor_team.cpp
  dynamic_plant.cpp
)
# MuJoCo and the pure layers only: files are read by io, scenarios resolved by app.
target_link_libraries(formsim_mujoco PUBLIC formsim_sim formsim_flight formsim_model mujoco::mujoco)
formsim_precompile(formsim_mujoco ${FORMSIM_PCH_CORE})
