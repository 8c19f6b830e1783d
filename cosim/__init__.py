"""The co-simulation engine and, on top of it, the command line and the Python API.

Engine, from the bottom up:

- :mod:`cosim.fmu`: FMU access (the only user of fmpy);
- :mod:`cosim.scenario`: scenario files, checked before anything runs;
- :mod:`cosim.plant`: port maps and the plant a scenario names;
- :mod:`cosim.master`: the master loop, its compiled cycle, the recorder and metrics;
- :mod:`cosim.analysis`, :mod:`cosim.sweep`, :mod:`cosim.doctor`: the linear analysis
  against a run, sweeps on Dask, the FMU doctor.

Composition (the only modules that call both a run and its report): :mod:`cosim.api` and
:mod:`cosim.cli`.
"""
