# End-to-end tests of the `liqcrit` executable: exit codes, one-line messages, output files.
file(GLOB LIQCRIT_APP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
liqcrit_add_test(liqcrit_app_tests SOURCES ${LIQCRIT_APP_TESTS} LIBS liqcrit::io liqcrit::figures liqcrit::criteria liqcrit::core
                 LABELS unit)
target_compile_definitions(liqcrit_app_tests PRIVATE LIQCRIT_EXE="$<TARGET_FILE:liqcrit>")
add_dependencies(liqcrit_app_tests liqcrit)
