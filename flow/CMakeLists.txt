# flow/: one block — the block, its boundary conditions, the residual and implicit-sweep
# drivers, the dual-time core, wall loads and point location. Knows nothing of other blocks.
flapsim_layer(flapsim_flow LINKS flapsim_kernels flapsim_meshgen flapsim_common TBB::tbb)
