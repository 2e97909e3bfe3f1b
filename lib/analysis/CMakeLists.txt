# liqcrit::analysis: `analyze` as a library (frames in, the criteria list's records out to a
# table, JSON, netCDF and a figure). Depends on criteria, io and figures.
file(GLOB LIQCRIT_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(liqcrit_analysis ${LIQCRIT_ANALYSIS_SOURCES})
add_library(liqcrit::analysis ALIAS liqcrit_analysis)
target_include_directories(liqcrit_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(liqcrit_analysis PUBLIC liqcrit::core
                      PRIVATE liqcrit::criteria liqcrit::io liqcrit::figures)
liqcrit_setup_target(liqcrit_analysis)
