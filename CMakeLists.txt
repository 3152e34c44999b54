cmake_minimum_required(VERSION 3.16)
project(oredem VERSION 0.1.0 DESCRIPTION "GPU-oriented DEM of polyhedral particles with Tavares breakage" LANGUAGES CXX)

# C++17 (Kokkos 3.4 with CUDA allows no more); the code also compiles as C++20 (Kokkos 5 needs it).
if(NOT DEFINED CMAKE_CXX_STANDARD)
  set(CMAKE_CXX_STANDARD 17)
endif()
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OREDEM_ENABLE_TESTS "Build the Catch2 tests" ON)
option(OREDEM_ENABLE_BENCHMARKS "Build the Google Benchmark executable oredem-bench" ON)

# ---- dependencies (Debian packages, and Kokkos from Kokkos_ROOT) ----
find_package(Kokkos REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
message(STATUS "oredem: Kokkos ${Kokkos_VERSION}, devices: ${Kokkos_DEVICES}")
# CUDA: configure with the host compiler (-DCMAKE_CXX_COMPILER=g++). For a CUDA Kokkos,
# find_package(Kokkos) then sets Kokkos' launcher (kokkos_compilation(GLOBAL)): compile and link
# commands of targets that depend on Kokkos::kokkos go to nvcc_wrapper; host-only targets (CGAL,
# Boost; they must not link Kokkos, directly or through oredem_core) stay with the host compiler.
if(Kokkos_ENABLE_CUDA AND CMAKE_CXX_COMPILER MATCHES "nvcc")
  message(WARNING "oredem: CMAKE_CXX_COMPILER is ${CMAKE_CXX_COMPILER}: every target, host-only ones "
    "included, goes through nvcc. Configure with -DCMAKE_CXX_COMPILER=g++ (scripts/check-cuda-build does).")
endif()

# Warnings for our own targets only (Kokkos and other imported headers are system headers).
add_library(oredem_warnings INTERFACE)
target_compile_options(oredem_warnings INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra>)

# oredem_module(NAME DIR [DEPS ...]): a library of every .cpp in DIR (INTERFACE when there is none).
function(oredem_module name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/*.cpp)
  if(sources)
    add_library(${name} STATIC ${sources})
    target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
    target_link_libraries(${name} PUBLIC ${ARGN} PRIVATE oredem_warnings)
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
    target_link_libraries(${name} INTERFACE ${ARGN})
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(breakage)
add_subdirectory(kernels)
add_subdirectory(engine)
add_subdirectory(io)
add_subdirectory(cases)
add_subdirectory(apps)

if(OREDEM_ENABLE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(OREDEM_ENABLE_BENCHMARKS)
  add_subdirectory(bench)
endif()
