# graph/: many blocks — overset connectivity, the multi-block solver and the oneTBB flow graph
# that schedules per-block sweeps and exchanges. Knows nothing of insects or case files.
flapsim_layer(flapsim_graph LINKS flapsim_flow flapsim_kernels flapsim_meshgen flapsim_common TBB::tbb)
