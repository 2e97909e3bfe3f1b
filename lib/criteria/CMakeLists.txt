# liqcrit::criteria: the list of criteria (core criteria + the 3D surface) that every output
# is written from.
add_library(liqcrit_criteria src/criteria_list.cpp)
add_library(liqcrit::criteria ALIAS liqcrit_criteria)
target_include_directories(liqcrit_criteria PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(liqcrit_criteria PUBLIC liqcrit::core PRIVATE liqcrit::surface3d)
liqcrit_setup_target(liqcrit_criteria)
