find_package(Catch2 2 REQUIRED)

# One test executable per module folder tests/<module>/ (all its test_*.cpp plus tests/main.cpp),
# registered with ctest twice: OpenMP on 1 and on 2 threads.
file(GLOB test_modules LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(module ${test_modules})
  if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${module})
    continue()
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/test_*.cpp)
  if(NOT sources)
    continue()
  endif()
  set(exe oredem_test_${module})
  add_executable(${exe} main.cpp ${sources})
  target_link_libraries(${exe} PRIVATE oredem_io oredem_engine oredem_kernels oredem_breakage oredem_core Catch2::Catch2 oredem_warnings)
  target_compile_definitions(${exe} PRIVATE OREDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(thread_counts 1 2)
  set(test_spec "")
  if(module STREQUAL "verification")
    set(thread_counts 2)  # DEM runs of the verification cases: long, so on 2 threads only
    set(test_spec "~[fragmentation]")  # the fragmentation case: a test of its own, below
  endif()
  foreach(threads ${thread_counts})
    # --durations: each test case's time goes to the log, so scripts/run-tests can list the slowest.
    add_test(NAME ${module}.omp${threads} COMMAND ${exe} ${test_spec} --durations yes)
    set_tests_properties(${module}.omp${threads} PROPERTIES
      ENVIRONMENT "OMP_NUM_THREADS=${threads};OMP_PROC_BIND=false"
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endforeach()
endforeach()

# The CI-sized fragmentation case (energies at and above E50 only, cases/verification/
# drop_weight_fragmentation_ci.yaml): a few minutes on 2 threads, so its time shows on its own line.
if(TARGET oredem_test_verification)
  add_test(NAME verification_fragmentation.omp2 COMMAND oredem_test_verification "[fragmentation]" --durations yes)
  set_tests_properties(verification_fragmentation.omp2 PROPERTIES
    ENVIRONMENT "OMP_NUM_THREADS=2;OMP_PROC_BIND=false"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    TIMEOUT 900)
endif()

# tests/cli runs the oredem executable itself.
if(TARGET oredem_test_cli)
  target_compile_definitions(oredem_test_cli PRIVATE OREDEM_EXE="$<TARGET_FILE:oredem>")
  add_dependencies(oredem_test_cli oredem)
endif()

# tests/fragmenter uses the host-only fragmenter (CGAL inside, plain header).
if(TARGET oredem_test_fragmenter)
  target_link_libraries(oredem_test_fragmenter PRIVATE oredem_fragmenter)
endif()

# tests/verification runs the CI versions of cases/verification/ through their driver.
if(TARGET oredem_test_verification)
  target_link_libraries(oredem_test_verification PRIVATE oredem_verification)
endif()
