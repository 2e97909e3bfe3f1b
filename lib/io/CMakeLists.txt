# liqcrit::io: readers and writers for netCDF (C API), HDF5 and CSV.
find_package(HDF5 REQUIRED COMPONENTS C HL)
find_library(NETCDF_C_LIBRARY netcdf REQUIRED)
find_path(NETCDF_INCLUDE_DIR netcdf.h REQUIRED)

file(GLOB LIQCRIT_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(liqcrit_io ${LIQCRIT_IO_SOURCES})
add_library(liqcrit::io ALIAS liqcrit_io)
target_include_directories(liqcrit_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(liqcrit_io SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS} ${NETCDF_INCLUDE_DIR})
target_link_libraries(liqcrit_io PUBLIC liqcrit::core
                      PRIVATE ${NETCDF_C_LIBRARY} ${HDF5_HL_LIBRARIES} ${HDF5_C_LIBRARIES})
liqcrit_setup_target(liqcrit_io)
