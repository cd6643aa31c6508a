# The Python module `egress`: the package python/egress (the Python API) and its extension
# egress/_core (pybind11, src/module.cpp), assembled under build/python/egress/ so that
#   PYTHONPATH=build/python python3 -c "import egress"
# works from the build tree. `pip install --no-build-isolation .` (setup.py) and
# `cmake --install` install the same two files.
pybind11_add_module(egress_python MODULE NO_EXTRAS src/module.cpp)  # NO_EXTRAS: no LTO, the layers as the programs use them
set_target_properties(egress_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/egress)
target_link_libraries(egress_python PRIVATE egress_opt egress_study egress_io)
add_custom_command(TARGET egress_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different
    ${CMAKE_CURRENT_SOURCE_DIR}/egress/__init__.py ${PROJECT_BINARY_DIR}/python/egress/__init__.py
  COMMENT "egress Python package in ${PROJECT_BINARY_DIR}/python")
# Under the install prefix, where Debian's python3 looks: /usr/local/lib/python3.X/dist-packages
# for the default prefix.
set(EGRESS_PYTHON_INSTALL_DIR "" CACHE PATH
  "Where cmake --install puts the egress package, relative to the install prefix (default lib/python3.X/dist-packages)")
set(egress_python_dir "${EGRESS_PYTHON_INSTALL_DIR}")
if(NOT egress_python_dir)
  set(egress_python_dir "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages")
endif()
install(TARGETS egress_python LIBRARY DESTINATION ${egress_python_dir}/egress)
install(FILES egress/__init__.py DESTINATION ${egress_python_dir}/egress)
