# liqcrit::sim: the reference simulator (2D DEM grains + grid pore pressure). Depends on io, core.
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
file(GLOB_RECURSE LIQCRIT_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(LIQCRIT_SIM_SOURCES)
  add_library(liqcrit_sim ${LIQCRIT_SIM_SOURCES})
  add_library(liqcrit::sim ALIAS liqcrit_sim)
  target_include_directories(liqcrit_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  # Eigen: the fluid's pressure systems are Eigen types in the public headers.
  target_link_libraries(liqcrit_sim PUBLIC liqcrit::io liqcrit::core Eigen3::Eigen
                        PRIVATE liqcrit::criteria OpenMP::OpenMP_CXX Boost::program_options)
  # Bit-identical results across builds: no fused multiply-add contraction.
  target_compile_options(liqcrit_sim PRIVATE -ffp-contract=off)
  # The batched kernel stencils select values without branches; without trapping math the
  # compiler may evaluate both sides and vectorise (values are unchanged: no flags are read).
  set_source_files_properties(src/fluid/tent_kernel.cpp PROPERTIES COMPILE_OPTIONS
                              -fno-trapping-math)
  # The batched pair kernel: the same, and sqrt without errno (its argument is a squared
  # distance), so that its loop vectorises.
  set_source_files_properties(src/contact/linear_batch.cpp PROPERTIES COMPILE_OPTIONS
                              "-fno-trapping-math;-fno-math-errno")
  liqcrit_setup_target(liqcrit_sim)
  # Pore fluid (src/fluid): FFTW for the FFT-preconditioned pressure solve along periodic x.
  find_library(FFTW3_LIBRARY fftw3 REQUIRED)
  target_link_libraries(liqcrit_sim PRIVATE ${FFTW3_LIBRARY})
endif()
if(LIQCRIT_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
add_subdirectory(study)
