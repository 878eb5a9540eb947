# The MuJoCo quadrotor plant (--plant dynamic): the compiled model, rotor physics, the plant.
add_library(formsim_mujoco
  mj_model.cpp
  mj_vehicle.cpp
  mjcf_import.cpp
  quadrotor_team.cpp
  dynamic_plant.cpp
  mujoco_runtime.cpp
)
# MuJoCo and the pure layers only: files are read by io, scenarios resolved by app. libmujoco is
# opened at its first call (mujoco_runtime.cpp says why), not linked: its headers and its path.
target_link_libraries(formsim_mujoco PUBLIC formsim_sim formsim_flight formsim_model
                      PRIVATE formsim_pugixml ${CMAKE_DL_LIBS})
target_include_directories(formsim_mujoco SYSTEM PUBLIC
                           $<TARGET_PROPERTY:mujoco::mujoco,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(formsim_mujoco PRIVATE
                           FORMSIM_MUJOCO_LIBRARY="$<TARGET_FILE:mujoco::mujoco>")
formsim_precompile(formsim_mujoco ${FORMSIM_PCH_CORE})
