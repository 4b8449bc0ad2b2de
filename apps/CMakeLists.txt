# apps/: the flapsim command line. Each cmd_*.cpp registers one sub-command (apps/command.hpp).
file(GLOB FLAPSIM_APPS_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(flapsim ${FLAPSIM_APPS_SRC})
target_link_libraries(flapsim PRIVATE flapsim_coupling flapsim_run flapsim_graph flapsim_flow flapsim_flight flapsim_meshgen flapsim_kernels
  flapsim_common CLI11::CLI11 TBB::tbb)
