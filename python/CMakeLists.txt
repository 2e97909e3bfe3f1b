# The Python module `liqcrit` (pybind11): the package python/liqcrit plus the extension
# _liqcrit, laid out under <build>/python so that PYTHONPATH=<build>/python imports it, and
# installed by `cmake --install` (with the liqcrit command) under the install prefix.
# Debian's interpreter (its numpy, xarray, dask and pytest are the ones the set-up installs).
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(LIQCRIT_PYTHON ${Python3_EXECUTABLE} CACHE INTERNAL "the interpreter of the Python module")
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_liqcrit NO_EXTRAS src/module.cpp)
target_link_libraries(_liqcrit PRIVATE liqcrit::analysis liqcrit::validation liqcrit::io liqcrit::criteria
                      liqcrit::core)
liqcrit_setup_target(_liqcrit)
set(LIQCRIT_PY_BUILD ${CMAKE_BINARY_DIR}/python/liqcrit)
set_target_properties(_liqcrit PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${LIQCRIT_PY_BUILD})
add_custom_command(OUTPUT ${LIQCRIT_PY_BUILD}/__init__.py
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/liqcrit/__init__.py
          ${LIQCRIT_PY_BUILD}/__init__.py
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/liqcrit/__init__.py)
add_custom_target(liqcrit_python_package ALL DEPENDS ${LIQCRIT_PY_BUILD}/__init__.py)
add_dependencies(_liqcrit liqcrit_python_package)
# Relative to the install prefix: <prefix>/lib/python3.N/dist-packages, which Debian's
# interpreter reads for the default prefix /usr/local (elsewhere: PYTHONPATH, or set
# LIQCRIT_PYTHON_DIR).
if(NOT LIQCRIT_PYTHON_DIR)
  set(LIQCRIT_PYTHON_DIR
      lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
endif()
install(TARGETS _liqcrit LIBRARY DESTINATION ${LIQCRIT_PYTHON_DIR}/liqcrit)
install(FILES liqcrit/__init__.py DESTINATION ${LIQCRIT_PYTHON_DIR}/liqcrit)
