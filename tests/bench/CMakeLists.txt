# Benchmarks (never run as tests): bench_surfaces writes CSV; run_surface_bench.sh runs the full
# table of docs/surfaces.md (see there for the commands).
add_executable(bench_surfaces bench_surfaces.cpp)
target_link_libraries(bench_surfaces PRIVATE liqcrit::surface3d liqcrit::core)
liqcrit_setup_target(bench_surfaces)

# Fluid kernels beside their references (Google Benchmark, Debian libbenchmark-dev): built when
# the library is installed and the simulator is built.
find_package(benchmark QUIET)
if(benchmark_FOUND AND TARGET liqcrit_sim)
  add_executable(bench_fluid_kernels bench_fluid_kernels.cpp)
  target_link_libraries(bench_fluid_kernels PRIVATE liqcrit::sim benchmark::benchmark)
  liqcrit_setup_target(bench_fluid_kernels)
endif()

# The one-shot analyze against the library's warm search (tests/bench/analyze_oneshot.sh writes
# its map with `bench_analyze map` and times both; docs/surfaces.md, "One-shot analyze").
if(benchmark_FOUND AND TARGET liqcrit_test_map_writer)
  add_executable(bench_analyze bench_analyze.cpp)
  target_link_libraries(bench_analyze PRIVATE liqcrit_test_map_writer liqcrit::analysis
                        liqcrit::criteria liqcrit::surface3d benchmark::benchmark)
  liqcrit_setup_target(bench_analyze)
endif()
