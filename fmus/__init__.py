"""Plant FMUs: C models, the FMI glue they share, their build, and a Python twin.

- ``Planar2R/``: the paper's plant (docs/plant.md) as a C model: ``config.h``, ``model.c``,
  ``variables.toml`` (the one table of variables), ``readme.md``.
- ``common/``: the FMI 2.0 / 3.0 glue every model is compiled with.
- :mod:`fmus.build`: ``build_fmu``, ``build_bundled``, ``ensure_bundled``.
- :mod:`fmus.twin`: ``Planar2RTwin``, the same plant in Python.
"""
