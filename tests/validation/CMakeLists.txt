# The validation library's units (events, scores, statistics, the run reader) against hand
# values and a brute-force reference.
liqcrit_add_test(liqcrit_validation_tests SOURCES test_validation_units.cpp test_roc.cpp
                 LIBS liqcrit::validation liqcrit::criteria liqcrit::io liqcrit::core LABELS unit)
target_include_directories(liqcrit_validation_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../io)
