"""Control laws, robot models, trajectories and linear analysis. No FMI, no I/O."""
