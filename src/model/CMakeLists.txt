# The team's MuJoCo model as text (MJCF) and the world's frame convention: pure (no MuJoCo, no
# files), so the plant, the renderer and export-model share one scene generator.
add_library(formsim_model
  palette.cpp
  scene_xml.cpp
)
target_link_libraries(formsim_model PUBLIC formsim_flight)
formsim_precompile(formsim_model ${FORMSIM_PCH_CORE})
