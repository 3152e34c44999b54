find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(bench_sources)
  add_executable(oredem-bench ${bench_sources})
  target_link_libraries(oredem-bench PRIVATE oredem_engine oredem_kernels oredem_breakage oredem_core benchmark::benchmark oredem_warnings)
endif()

# Short runs of the benchmarks as ctests (OpenMP, 2 threads, label "bench"): each settled bed,
# BM_SettledBed/<shape>/<N>, as a ctest of its own, bench.settled_bed.<shape>.<N>, with a short
# settle (2000 steps for 1e3, 250 for 1e4, none for 1e5) so that it checks that the benchmark
# runs and reports, not its figures (see bench/RESULTS.md for those); and the neighbour-list
# builds with a small minimum time.
if(TARGET oredem-bench AND OREDEM_ENABLE_TESTS)
  foreach(shape shape1 box8 sphere)
    foreach(n 1000 10000 100000)
      if(n EQUAL 1000)
        set(cap 2000)
      elseif(n EQUAL 10000)
        set(cap 250)
      else()
        set(cap 0)
      endif()
      add_test(NAME bench.settled_bed.${shape}.${n} COMMAND oredem-bench "--benchmark_filter=BM_SettledBed/${shape}/${n}/")
      set_tests_properties(bench.settled_bed.${shape}.${n} PROPERTIES
        ENVIRONMENT "OMP_NUM_THREADS=2;OMP_PROC_BIND=false;OREDEM_BENCH_SETTLE_CAP=${cap}"
        LABELS bench TIMEOUT 600
        # Not a pass either: a filter that matches nothing, or a benchmark that skips with an error
        # (the exit code is checked as well).
        FAIL_REGULAR_EXPRESSION "Failed to match any benchmarks;ERROR OCCURRED")
    endforeach()
  endforeach()
  # The smallest burst of breakages, BM_BreakageBurst/10000/1, with a short relaxation of its bed
  # (20 steps instead of 100): a few seconds.
  add_test(NAME bench.breakage_burst_short COMMAND oredem-bench "--benchmark_filter=BM_BreakageBurst/10000/1/")
  set_tests_properties(bench.breakage_burst_short PROPERTIES
    ENVIRONMENT "OMP_NUM_THREADS=2;OMP_PROC_BIND=false;OREDEM_BURST_RELAX_STEPS=20"
    LABELS bench TIMEOUT 600
    FAIL_REGULAR_EXPRESSION "Failed to match any benchmarks;ERROR OCCURRED")
  add_test(NAME bench.neighbor_short COMMAND oredem-bench "--benchmark_filter=BM_NeighborBuild" --benchmark_min_time=0.01)
  set_tests_properties(bench.neighbor_short PROPERTIES
    ENVIRONMENT "OMP_NUM_THREADS=2;OMP_PROC_BIND=false" LABELS bench TIMEOUT 600)
endif()
