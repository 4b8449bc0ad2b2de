# run/: case reading for flow runs, the run driver (history, probes, fields, checkpoints,
# restart, Ctrl-C) and the outputs.
flapsim_layer(flapsim_run LINKS flapsim_graph flapsim_flow flapsim_meshgen flapsim_common)
