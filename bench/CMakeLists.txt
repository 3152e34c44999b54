find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(bench_sources)
  add_executable(oredem-bench ${bench_sources})
  target_link_libraries(oredem-bench PRIVATE oredem_kernels oredem_breakage oredem_core benchmark::benchmark oredem_warnings)
endif()

# Short runs of the benchmarks as ctests (OpenMP, 2 threads): the 1000-particle settled beds
# (a short settle; the 1e4 and 1e5 beds are left to manual runs, see bench/RESULTS.md) and
# the neighbour-list builds with a small minimum time.
if(TARGET oredem-bench AND OREDEM_ENABLE_TESTS)
  add_test(NAME bench.settled_bed_short COMMAND oredem-bench "--benchmark_filter=BM_SettledBed/.*/1000/")
  add_test(NAME bench.neighbor_short COMMAND oredem-bench "--benchmark_filter=BM_NeighborBuild" --benchmark_min_time=0.01)
  set_tests_properties(bench.settled_bed_short bench.neighbor_short PROPERTIES
    ENVIRONMENT "OMP_NUM_THREADS=2;OMP_PROC_BIND=false" LABELS bench TIMEOUT 600)
  # The ctest checks that the benchmarks run, not their figures: a short settle keeps it quick.
  set_tests_properties(bench.settled_bed_short PROPERTIES
    ENVIRONMENT "OMP_NUM_THREADS=2;OMP_PROC_BIND=false;OREDEM_BENCH_SETTLE_CAP=2000")
endif()
