file(GLOB LIQCRIT_IO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
liqcrit_add_test(liqcrit_io_tests SOURCES ${LIQCRIT_IO_TESTS} LIBS liqcrit::io LABELS unit)

# Timing of one-frame reads against whole-series reads (run by hand; not a test).
add_executable(liqcrit_io_bench_frame_read bench_frame_read.cpp)
target_link_libraries(liqcrit_io_bench_frame_read PRIVATE liqcrit::io)
liqcrit_setup_target(liqcrit_io_bench_frame_read)
