# Off-screen rendering and video: OSMesa + MuJoCo's renderer, overlays, PNG frames and
# MP4 through the ffmpeg program. libOSMesa is opened at run time (offscreen.hpp explains why);
# only its header is needed here.
add_library(formsim_render
  offscreen.cpp
  bitmap_font.cpp
  image.cpp
  team_scene.cpp
  cameras.cpp
  overlays.cpp
  team_renderer.cpp
  yuv.cpp
  ffmpeg_encoder.cpp
  frame_sinks.cpp
)
target_include_directories(formsim_render PRIVATE ${OSMESA_INCLUDE_DIR})
target_link_libraries(formsim_render PUBLIC formsim_mujoco formsim_io PRIVATE formsim_png Threads::Threads ${CMAKE_DL_LIBS})
formsim_precompile(formsim_render ${FORMSIM_PCH_IO})
