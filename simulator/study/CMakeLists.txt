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
find_package(MPI COMPONENTS C)
if(MPI_C_FOUND)
  target_link_libraries(liqcrit_study PRIVATE MPI::MPI_C)
  # The C API only (OpenMPI and MPICH otherwise pull in their deprecated C++ bindings).
  target_compile_definitions(liqcrit_study PRIVATE LIQCRIT_HAVE_MPI=1 OMPI_SKIP_MPICXX=1
                                                   MPICH_SKIP_MPICXX=1)
endif()
