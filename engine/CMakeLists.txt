# The host engine: a run's state and its step as named stages (stages/, one file per stage),
# the timestep rule, the breakage orchestration and the checkpoint state. It launches the device
# kernels of kernels/.
file(GLOB engine_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/stages/*.cpp)
add_library(oredem_engine STATIC ${engine_sources})
target_include_directories(oredem_engine PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(oredem_engine PUBLIC oredem_kernels oredem_breakage oredem_core PRIVATE oredem_warnings)
