# The Python API: the package formsim, built into <build>/python/formsim so that
# `PYTHONPATH=<build>/python /usr/bin/python3 -c "import formsim"` works after the build, and
# installed by `cmake --install` where Debian's python3 finds it.
#
# python/formsim/__init__.py   the documented API (pure Python over the extension), type hints
#                              inline (py.typed marks the package as typed)
# python/formsim_module.cpp    the extension formsim._formsim (pybind11 over app::RunSession)

set(FORMSIM_PYTHON_PACKAGE_DIR "${PROJECT_BINARY_DIR}/python/formsim")

# NO_EXTRAS: no link-time optimisation (it doubled the link on 2 cores for nothing measurable:
# the loop is in the static libraries, compiled without LTO anyway).
pybind11_add_module(_formsim MODULE NO_EXTRAS formsim_module.cpp)
target_link_libraries(_formsim PRIVATE formsim_app)
set_target_properties(_formsim PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY "${FORMSIM_PYTHON_PACKAGE_DIR}"
  # The app layer keeps its symbols hidden from other extensions loaded into the same process.
  CXX_VISIBILITY_PRESET hidden)

set(FORMSIM_PYTHON_FILES __init__.py py.typed)
foreach(f IN LISTS FORMSIM_PYTHON_FILES)
  # configure_file re-runs when the source changes, so the build folder always has the current copy.
  configure_file(formsim/${f} "${FORMSIM_PYTHON_PACKAGE_DIR}/${f}" COPYONLY)
endforeach()

# FORMSIM_PYTHON_INSTALL_DIR (top-level CMakeLists.txt): where Debian's python3 finds it.
install(TARGETS _formsim LIBRARY DESTINATION "${FORMSIM_PYTHON_INSTALL_DIR}/formsim")
foreach(f IN LISTS FORMSIM_PYTHON_FILES)
  install(FILES "${FORMSIM_PYTHON_PACKAGE_DIR}/${f}" DESTINATION "${FORMSIM_PYTHON_INSTALL_DIR}/formsim")
endforeach()
