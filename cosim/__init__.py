"""FMU access, the co-simulation master, scenarios, run folders, sweeps and the CLI."""
