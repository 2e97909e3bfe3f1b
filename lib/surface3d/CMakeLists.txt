# liqcrit::surface3d: exact 3D graph surfaces by minimum s-t cut. Depends on liqcrit::core and
# the max-flow libraries (LEMON 1.3, Boost licence; Boost.Graph, BSL-1.0, header-only), so that
# liqcrit_core needs no library beyond the C++ standard one.
find_package(Boost 1.74 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LEMON REQUIRED IMPORTED_TARGET lemon)

file(GLOB LIQCRIT_SURFACE3D_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(liqcrit_surface3d ${LIQCRIT_SURFACE3D_SOURCES})
add_library(liqcrit::surface3d ALIAS liqcrit_surface3d)
target_include_directories(liqcrit_surface3d PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(liqcrit_surface3d PUBLIC liqcrit::core PRIVATE Boost::boost PkgConfig::LEMON)
liqcrit_setup_target(liqcrit_surface3d)
