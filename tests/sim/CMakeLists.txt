# Simulator tests. The pore-fluid tests (test_fluid*.cpp) are their own executable so that the
# DEM and fluid suites build and fail independently; both link liqcrit::sim.
file(GLOB LIQCRIT_SIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
file(GLOB LIQCRIT_FLUID_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_fluid*.cpp)
if(LIQCRIT_FLUID_TESTS)
  list(REMOVE_ITEM LIQCRIT_SIM_TESTS ${LIQCRIT_FLUID_TESTS})
  liqcrit_add_test(liqcrit_fluid_tests SOURCES ${LIQCRIT_FLUID_TESTS} LIBS liqcrit::sim
                   LABELS unit)
endif()
if(LIQCRIT_SIM_TESTS)
  find_library(LIQCRIT_NETCDF_C netcdf REQUIRED)
  liqcrit_add_test(liqcrit_sim_tests SOURCES ${LIQCRIT_SIM_TESTS}
                   LIBS liqcrit::sim ${LIQCRIT_NETCDF_C} LABELS unit)
endif()

# Opt-in DEM validation (the dry layer's steady friction against mu(I), docs/simulator.md):
#   ctest --test-dir build/release -L validation -R DryFriction --output-on-failure -V
file(GLOB LIQCRIT_DEM_VALIDATION CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/validation/validation_dem*.cpp)
if(LIQCRIT_DEM_VALIDATION)
  liqcrit_add_test(liqcrit_dem_validation SOURCES ${LIQCRIT_DEM_VALIDATION}
                   LIBS liqcrit::sim LABELS validation)
endif()

# Opt-in pore-fluid validations that print the tables of docs/fluid.md:
#   ctest --test-dir build/release -L validation -R Fluid --output-on-failure -V
file(GLOB LIQCRIT_FLUID_VALIDATION CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/validation/validation_fluid*.cpp)
if(LIQCRIT_FLUID_VALIDATION)
  liqcrit_add_test(liqcrit_fluid_validation SOURCES ${LIQCRIT_FLUID_VALIDATION}
                   LIBS liqcrit::sim LABELS validation)
endif()

# Opt-in: the shipped undrained scene liquefies (P_mean -> sigma_n, mu_a < 0.01; docs/fluid.md):
#   ctest --test-dir build/release -L validation -R UndrainedLiquefaction --output-on-failure -V
file(GLOB LIQCRIT_UNDRAINED_VALIDATION CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/validation/validation_undrained*.cpp)
if(LIQCRIT_UNDRAINED_VALIDATION)
  find_library(LIQCRIT_NETCDF_C netcdf REQUIRED)
  liqcrit_add_test(liqcrit_undrained_validation SOURCES ${LIQCRIT_UNDRAINED_VALIDATION}
                   LIBS liqcrit::sim ${LIQCRIT_NETCDF_C} LABELS validation)
endif()
