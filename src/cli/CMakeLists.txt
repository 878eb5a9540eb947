add_executable(formsim main.cpp sweep_progress.cpp)
target_link_libraries(formsim PRIVATE formsim_app CLI11::CLI11)
target_compile_definitions(formsim PRIVATE FORMSIM_VERSION="${PROJECT_VERSION}")
if(FORMSIM_STATIC_DEPS)
  # The top-level CMakeLists.txt says why (start-up time).
  set_target_properties(formsim PROPERTIES FORMSIM_STATIC_DEPS ON)
  target_link_options(formsim PRIVATE -static-libstdc++ -static-libgcc)
endif()
if(FORMSIM_LTO)
  # The link-time optimisation of the loop's libraries (top-level CMakeLists.txt).
  target_compile_options(formsim PRIVATE -flto=auto)
  target_link_options(formsim PRIVATE -flto=auto)
endif()
