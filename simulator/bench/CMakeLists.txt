# Simulator benchmark: particle-steps per second on the paper's layer in steady shear, and the
# LAMMPS input for the same scene (run side by side by run_bench.sh).
add_executable(liqcrit_bench_shear bench_shear.cpp)
target_link_libraries(liqcrit_bench_shear PRIVATE liqcrit::sim)
liqcrit_setup_target(liqcrit_bench_shear)
