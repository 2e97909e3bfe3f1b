# liqcrit::sim: the reference simulator (2D DEM grains + grid pore pressure). Depends on io, core.
file(GLOB_RECURSE LIQCRIT_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(LIQCRIT_SIM_SOURCES)
  add_library(liqcrit_sim ${LIQCRIT_SIM_SOURCES})
  add_library(liqcrit::sim ALIAS liqcrit_sim)
  target_include_directories(liqcrit_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(liqcrit_sim PUBLIC liqcrit::io liqcrit::core)
  liqcrit_setup_target(liqcrit_sim)
endif()
