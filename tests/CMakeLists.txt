find_package(GTest REQUIRED)
include(GoogleTest)

# liqcrit_add_test(NAME SOURCES a.cpp b.cpp LIBS lib... LABELS unit|regression|validation)
# One executable per call; every gtest case becomes a ctest test carrying the labels.
function(liqcrit_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support)
  liqcrit_setup_target(${name})
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS "${T_LABELS}"
               ENVIRONMENT "LIQCRIT_SOURCE_DIR=${PROJECT_SOURCE_DIR};LIQCRIT_BINARY_DIR=${PROJECT_BINARY_DIR}"
    DISCOVERY_TIMEOUT 60)
endfunction()

foreach(area core criteria io surrogates validation sim study apps)
  if(area STREQUAL "sim" AND NOT TARGET liqcrit_sim)
    continue()
  endif()
  if(area STREQUAL "study" AND NOT TARGET liqcrit_study)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
if(TARGET _liqcrit)
  add_subdirectory(python)
endif()
if(LIQCRIT_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
