# Project-wide compile flags, applied to liqcrit targets through liqcrit_setup_target().
add_library(liqcrit_flags INTERFACE)
target_compile_options(liqcrit_flags INTERFACE -Wall -Wextra -Wshadow -Wconversion -Wpedantic)
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  # Clang's -Wconversion also covers sign conversions, which GCC's does not in C++: the same set.
  target_compile_options(liqcrit_flags INTERFACE -Wno-sign-conversion)
endif()
if(LIQCRIT_WERROR)
  target_compile_options(liqcrit_flags INTERFACE -Werror)
endif()
if(LIQCRIT_SANITIZE)
  target_compile_options(liqcrit_flags INTERFACE -fsanitize=address,undefined
                                                 -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(liqcrit_flags INTERFACE -fsanitize=address,undefined)
endif()

if(LIQCRIT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LIQCRIT_FUZZ needs clang (libFuzzer): use the `fuzz` preset")
  endif()
  # Coverage instrumentation for every liqcrit target; the fuzz targets add the driver.
  target_compile_options(liqcrit_flags INTERFACE -fsanitize=fuzzer-no-link)
  target_link_options(liqcrit_flags INTERFACE -fsanitize=fuzzer-no-link)
endif()

function(liqcrit_setup_target target)
  target_link_libraries(${target} PRIVATE liqcrit_flags)
endfunction()
