file(GLOB LIQCRIT_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# The 3D min-cut tests need liqcrit_surface3d (max-flow libraries); core tests stay core-only.
list(FILTER LIQCRIT_CORE_TESTS EXCLUDE REGEX "test_surface3d[^/]*\\.cpp$")
liqcrit_add_test(liqcrit_core_tests SOURCES ${LIQCRIT_CORE_TESTS} LIBS liqcrit::core LABELS unit)
file(GLOB LIQCRIT_SURFACE3D_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_surface3d*.cpp)
if(LIQCRIT_SURFACE3D_TESTS)
  liqcrit_add_test(liqcrit_surface3d_tests SOURCES ${LIQCRIT_SURFACE3D_TESTS}
                   LIBS liqcrit::surface3d LABELS unit)
endif()
