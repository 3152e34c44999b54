# Case files in, results out (HDF5 output with XDMF sidecars, CSV series, checkpoints).
# HDF5's C API (Debian: libhdf5-dev, serial headers under /usr/include/hdf5/serial). Host only:
# hdf5.h is included by io/*.cpp and the io tests (which read the files back), never by a
# header that a kernel includes. PUBLIC so that the tests find the headers.
enable_language(C)  # FindHDF5 try-compiles a C program for its C component
find_package(HDF5 REQUIRED COMPONENTS C)
# The run's checkpoint schema and series (RunCheckpoint, RunSeries) read the simulation's state:
# io links the kernels (which never include io).
oredem_module(oredem_io io oredem_engine oredem_kernels oredem_core oredem_breakage yaml-cpp)
if(TARGET HDF5::HDF5)
  target_link_libraries(oredem_io PUBLIC HDF5::HDF5)
else()
  target_include_directories(oredem_io SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
  target_compile_definitions(oredem_io PUBLIC ${HDF5_DEFINITIONS})
  target_link_libraries(oredem_io PUBLIC ${HDF5_LIBRARIES})
endif()
# io::data_dir() falls back to the source tree (cases/, io/plot/) when OREDEM_DATA_DIR is not set.
target_compile_definitions(oredem_io PRIVATE OREDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
