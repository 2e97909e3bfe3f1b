# The map-series writer the tests make their inputs with (netCDF C API; test support only).
find_library(LIQCRIT_TEST_NETCDF netcdf REQUIRED)
find_path(LIQCRIT_TEST_NETCDF_INCLUDE netcdf.h REQUIRED)
add_library(liqcrit_test_map_writer STATIC map_writer.cpp)
target_include_directories(liqcrit_test_map_writer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           SYSTEM PRIVATE ${LIQCRIT_TEST_NETCDF_INCLUDE})
target_link_libraries(liqcrit_test_map_writer PUBLIC liqcrit::io liqcrit::core
                      PRIVATE ${LIQCRIT_TEST_NETCDF})
liqcrit_setup_target(liqcrit_test_map_writer)

file(GLOB LIQCRIT_IO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
liqcrit_add_test(liqcrit_io_tests SOURCES ${LIQCRIT_IO_TESTS}
                 LIBS liqcrit_test_map_writer liqcrit::io LABELS unit)
# test_frame_decode_fast_path.cpp compares the readers' internal fast path with its reference.
target_include_directories(liqcrit_io_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/io/src)

# Timing of one-frame reads against whole-series reads (run by hand; not a test).
add_executable(liqcrit_io_bench_frame_read bench_frame_read.cpp)
target_link_libraries(liqcrit_io_bench_frame_read PRIVATE liqcrit_test_map_writer liqcrit::io)
liqcrit_setup_target(liqcrit_io_bench_frame_read)
