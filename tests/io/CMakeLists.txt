file(GLOB LIQCRIT_IO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
liqcrit_add_test(liqcrit_io_tests SOURCES ${LIQCRIT_IO_TESTS} LIBS liqcrit::io LABELS unit)
