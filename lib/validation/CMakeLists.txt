# liqcrit::validation: scores of the in-run criteria against the friction drops of simulator
# runs (events, episodes, scores, bootstrap, nulls, the outputs). Depends on criteria, io,
# surrogates and figures; `liqcrit validate` and Python call it.
file(GLOB LIQCRIT_VALIDATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(liqcrit_validation ${LIQCRIT_VALIDATION_SOURCES})
add_library(liqcrit::validation ALIAS liqcrit_validation)
target_include_directories(liqcrit_validation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(liqcrit_validation PUBLIC liqcrit::figures liqcrit::core liqcrit::surrogates
                      PRIVATE liqcrit::criteria liqcrit::io)
liqcrit_setup_target(liqcrit_validation)
