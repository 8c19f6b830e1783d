"""Plant FMUs: C models, the FMI glue they share, their build, and a Python twin.

- ``Planar2R/``: the paper's plant, generated from the bundled robot planar2r
  (``python -m fmus.generate.bundled``): ``config.h``, ``model.c``, ``variables.toml`` (the
  one table of variables), ``readme.md`` and the robot's C library ``planar2r.{h,c}``.
- ``common/``: the FMI 2.0 / 3.0 glue every model is compiled with.
- :mod:`fmus.generate`: the C library and the plant FMU of any derived robot.
- :mod:`fmus.build`: ``build_fmu``, ``build_bundled``, ``ensure_bundled``.
- :mod:`fmus.twin`: ``PlantTwin`` (``Planar2RTwin``), the same plant in Python.
"""
