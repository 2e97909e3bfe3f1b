# liqcrit::core: the criterion (field model, metrics, surface searches). Depends on the C++
# standard library only.
add_library(liqcrit_core
  core/src/coarse_grain.cpp
  core/src/field.cpp
  core/src/planar.cpp
)
file(GLOB LIQCRIT_CORE_EXTRA CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/src/surface/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/core/src/criteria/*.cpp)
target_sources(liqcrit_core PRIVATE ${LIQCRIT_CORE_EXTRA})
add_library(liqcrit::core ALIAS liqcrit_core)
target_include_directories(liqcrit_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
liqcrit_setup_target(liqcrit_core)

# liqcrit::io: file formats (netCDF, HDF5, CSV). Depends on core.
add_subdirectory(io)
# liqcrit::surface3d: exact 3D surfaces by minimum cut (core + max-flow libraries).
add_subdirectory(surface3d)
# liqcrit::criteria: the list of criteria every output is written from (core + surface3d).
add_subdirectory(criteria)
# liqcrit::figures: the SVG drawings (analyze's map, validate's history). Depends on core.
add_library(liqcrit_figures figures/src/map_figure.cpp figures/src/validation_figure.cpp)
add_library(liqcrit::figures ALIAS liqcrit_figures)
target_include_directories(liqcrit_figures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/figures/include)
target_link_libraries(liqcrit_figures PUBLIC liqcrit::core)
liqcrit_setup_target(liqcrit_figures)
# liqcrit::surrogates: surrogate maps for the nulls (core + FFTW3).
add_subdirectory(surrogates)
# liqcrit::validation: the in-run criteria scored against friction drops (criteria, io, figures).
add_subdirectory(validation)
# liqcrit::analysis: `analyze` as a library (criteria, io, figures).
add_subdirectory(analysis)
