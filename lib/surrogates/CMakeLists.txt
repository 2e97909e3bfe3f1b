# liqcrit::surrogates: surrogate maps for the null tests of the surface's excess over the plane
# (row shifts, multivariate phase randomisation, IAAFT). Depends on core and FFTW3.
find_library(FFTW3_LIBRARY fftw3 REQUIRED)
find_path(FFTW3_INCLUDE_DIR fftw3.h REQUIRED)
file(GLOB LIQCRIT_SURROGATES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(liqcrit_surrogates ${LIQCRIT_SURROGATES_SOURCES})
add_library(liqcrit::surrogates ALIAS liqcrit_surrogates)
target_include_directories(liqcrit_surrogates PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(liqcrit_surrogates SYSTEM PRIVATE ${FFTW3_INCLUDE_DIR})
target_link_libraries(liqcrit_surrogates PUBLIC liqcrit::core PRIVATE ${FFTW3_LIBRARY})
liqcrit_setup_target(liqcrit_surrogates)
