# The study library: study files, result texts, run summaries and the index (no processes run).
file(GLOB LIQCRIT_STUDY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
liqcrit_add_test(liqcrit_study_tests SOURCES ${LIQCRIT_STUDY_TESTS}
                 LIBS liqcrit::study liqcrit::io LABELS unit)
