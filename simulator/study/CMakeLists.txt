# liqcrit::study: study files, per-variant results, the study index and the scheduler that runs
# every variant as a `liqcrit simulate` process (local pool or MPI). Depends on sim, io, criteria.
if(NOT TARGET liqcrit_sim)
  return()
endif()
file(GLOB LIQCRIT_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(liqcrit_study ${LIQCRIT_STUDY_SOURCES})
add_library(liqcrit::study ALIAS liqcrit_study)
target_include_directories(liqcrit_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(liqcrit_study PUBLIC liqcrit::sim liqcrit::io
                      PRIVATE liqcrit::criteria Boost::program_options)
liqcrit_setup_target(liqcrit_study)
# Studies run over MPI when the build finds it (Debian: libopenmpi-dev); without it, only the
# local pool (jobs).
# Only the plugin liqcrit_study_mpi links MPI; the study loads it (dlopen) when it runs under
# mpirun or srun, so that no other command maps libmpi and what it pulls in (src/mpi_calls.hpp).
# It is built beside the liqcrit executable, where the study looks first, and installed in
# LIBDIR/liqcrit.
find_package(MPI COMPONENTS C)
if(MPI_C_FOUND)
  include(GNUInstallDirs)
  add_library(liqcrit_study_mpi MODULE ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_plugin.cpp)
  set_target_properties(liqcrit_study_mpi PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY
                                                     ${CMAKE_BINARY_DIR}/apps)
  target_link_libraries(liqcrit_study_mpi PRIVATE MPI::MPI_C)
  # The C API only (OpenMPI and MPICH otherwise pull in their deprecated C++ bindings).
  target_compile_definitions(liqcrit_study_mpi PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  liqcrit_setup_target(liqcrit_study_mpi)
  install(TARGETS liqcrit_study_mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/liqcrit)
  target_compile_definitions(
    liqcrit_study PRIVATE LIQCRIT_HAVE_MPI=1
                          LIQCRIT_MPI_PLUGIN_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/liqcrit")
  target_link_libraries(liqcrit_study PRIVATE ${CMAKE_DL_LIBS})
endif()
