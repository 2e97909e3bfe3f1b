# The Python module's tests (pytest from Debian), against the build tree's module and command.
add_test(NAME python.liqcrit
         COMMAND ${LIQCRIT_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python.liqcrit PROPERTIES LABELS unit
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;LIQCRIT_EXE=$<TARGET_FILE:liqcrit>;LIQCRIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
