add_library(formsim_app
  data_dir.cpp
  plant_factory.cpp
  run.cpp
  compare.cpp
  export_model.cpp
  plot.cpp
  video.cpp
  track.cpp
  video_recorder.cpp
  sweep.cpp
)
target_link_libraries(formsim_app PUBLIC formsim_io formsim_mujoco formsim_render)
formsim_precompile(formsim_app ${FORMSIM_PCH_IO})
target_compile_definitions(formsim_app PRIVATE
  FORMSIM_SOURCE_DATA_DIR="${FORMSIM_SOURCE_DATA_DIR}"
  FORMSIM_BUILD_DIR="${PROJECT_BINARY_DIR}"
  FORMSIM_DATA_FROM_BINDIR="${FORMSIM_DATA_FROM_BINDIR}"
  FORMSIM_DATA_FROM_PYTHONDIR="${FORMSIM_DATA_FROM_PYTHONDIR}")
