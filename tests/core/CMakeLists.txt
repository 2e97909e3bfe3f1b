file(GLOB LIQCRIT_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
liqcrit_add_test(liqcrit_core_tests SOURCES ${LIQCRIT_CORE_TESTS} LIBS liqcrit::core LABELS unit)
