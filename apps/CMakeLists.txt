find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
file(GLOB LIQCRIT_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/liqcrit/*.cpp)
if(NOT TARGET liqcrit_sim)
  # Built without the simulator (-DLIQCRIT_BUILD_SIMULATOR=OFF): `simulate` says so.
  list(FILTER LIQCRIT_APP_SOURCES EXCLUDE REGEX "/(simulate|study|study_file|study_results)\\.cpp$")
  list(APPEND LIQCRIT_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/without_simulator/simulate.cpp)
endif()
add_executable(liqcrit ${LIQCRIT_APP_SOURCES})
target_link_libraries(liqcrit PRIVATE liqcrit::analysis liqcrit::validation liqcrit::io
                      liqcrit::figures liqcrit::criteria liqcrit::core Boost::program_options)
if(TARGET liqcrit_sim)
  target_link_libraries(liqcrit PRIVATE liqcrit::sim)
  target_compile_definitions(liqcrit PRIVATE LIQCRIT_HAVE_SIMULATOR=1)
  # `study` runs over MPI when the build finds it (Debian: libopenmpi-dev); without it, only
  # the local pool (--jobs).
  find_package(MPI COMPONENTS C)
  if(MPI_C_FOUND)
    target_link_libraries(liqcrit PRIVATE MPI::MPI_C)
    # The C API only (OpenMPI and MPICH otherwise pull in their deprecated C++ bindings).
    target_compile_definitions(liqcrit PRIVATE LIQCRIT_HAVE_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  endif()
  find_library(LIQCRIT_APP_NETCDF netcdf REQUIRED)
  target_link_libraries(liqcrit PRIVATE ${LIQCRIT_APP_NETCDF})
endif()
target_compile_definitions(liqcrit PRIVATE LIQCRIT_VERSION="${PROJECT_VERSION}")
liqcrit_setup_target(liqcrit)
install(TARGETS liqcrit RUNTIME DESTINATION bin)
