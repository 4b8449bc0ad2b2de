# Google Benchmark: kernel micro-benchmarks and whole pseudo-iteration / physical-step benchmarks.
file(GLOB_RECURSE FLAPSIM_BENCH_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(flapsim_bench ${FLAPSIM_BENCH_SRC})
target_link_libraries(flapsim_bench PRIVATE flapsim_coupling flapsim_run flapsim_graph flapsim_flow flapsim_flight flapsim_meshgen
  flapsim_kernels flapsim_common benchmark::benchmark TBB::tbb)
