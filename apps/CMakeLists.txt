file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(oredem ${app_sources})
target_link_libraries(oredem PRIVATE oredem_verification oredem_scene oredem_io oredem_engine oredem_kernels oredem_breakage oredem_core oredem_warnings)
target_compile_definitions(oredem PRIVATE OREDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
