"""Plant FMUs: C models, the FMI glue they share, their build, and a Python twin.

- ``plant/model.c``: the plant's equations, one file for every robot, on the robot's tables
  and kernels (``controller/native/c``).
- ``common/``: the FMI 2.0 / 3.0 glue every model is compiled with.
- :mod:`fmus.generate`: a derived robot's plant model folder (its tables as C, config.h,
  variables.toml, readme) and its FMUs.
- :mod:`fmus.bundled`: the bundled plant Planar2R, generated from the robot planar2r;
  ``build_bundled``, ``ensure_bundled``.
- :mod:`fmus.build`: ``build_fmu`` for any model folder (sources/, documentation, archive).
- :mod:`fmus.controller`: the controller FMU of a scenario.
- :mod:`fmus.twin`: ``PlantTwin`` (``Planar2RTwin``), the same plant in Python.
"""
