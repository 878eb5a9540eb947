# The MuJoCo quadrotor plant (--plant dynamic): airframe files, scene generation, physics.
add_library(formsim_mujoco
  airframe_loader.cpp
  palette.cpp
  scene_xml.cpp
  mj_model.cpp
  quadrotor_team.cpp
  worker_pool.cpp
  dynamic_plant.cpp
)
target_link_libraries(formsim_mujoco PUBLIC formsim_sim formsim_flight mujoco::mujoco yaml-cpp
  Threads::Threads)
