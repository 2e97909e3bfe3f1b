file(GLOB LIQCRIT_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# The 3D min-cut tests need liqcrit_surface3d (max-flow libraries); core tests stay core-only.
# *_slow.cpp files are long sweeps, labelled `slow` (ctest -L slow).
list(FILTER LIQCRIT_CORE_TESTS EXCLUDE REGEX "(test_surface3d[^/]*|_slow)\\.cpp$")
liqcrit_add_test(liqcrit_core_tests SOURCES ${LIQCRIT_CORE_TESTS} LIBS liqcrit::core LABELS unit)
file(GLOB LIQCRIT_SURFACE3D_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_surface3d*.cpp)
list(FILTER LIQCRIT_SURFACE3D_TESTS EXCLUDE REGEX "_slow\\.cpp$")
if(LIQCRIT_SURFACE3D_TESTS)
  liqcrit_add_test(liqcrit_surface3d_tests SOURCES ${LIQCRIT_SURFACE3D_TESTS}
                   LIBS liqcrit::surface3d LABELS unit)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_surface_sweep_slow.cpp)
  liqcrit_add_test(liqcrit_surface_sweep_tests SOURCES test_surface_sweep_slow.cpp
                   LIBS liqcrit::surface3d LABELS slow)
endif()
