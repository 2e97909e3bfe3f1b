# Benchmarks (never run as tests): bench_surfaces writes CSV; run_surface_bench.sh runs the full
# table of docs/surfaces.md (see there for the commands).
add_executable(bench_surfaces bench_surfaces.cpp)
target_link_libraries(bench_surfaces PRIVATE liqcrit::surface3d liqcrit::core)
liqcrit_setup_target(bench_surfaces)
