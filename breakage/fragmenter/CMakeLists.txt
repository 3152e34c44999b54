# Host-only fragmenter (CGAL). It must not link Kokkos, oredem_core or oredem_breakage: in a CUDA
# build every target linking Kokkos is compiled by nvcc, and CGAL/Boost must not go through it.
find_package(CGAL REQUIRED)
add_library(oredem_fragmenter STATIC Clip.cpp Laguerre.cpp)
target_include_directories(oredem_fragmenter PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(oredem_fragmenter PRIVATE CGAL::CGAL oredem_warnings)
