"""What every part of robocosim shares: its errors and the formats of what it writes.

- :mod:`robocosim.errors`: every exception robocosim raises on purpose.
- :mod:`robocosim.tomlio`: reading and writing TOML with errors that name the file.
- :mod:`robocosim.keys`: the typed key tables that validate TOML input and document it.
- :mod:`robocosim.runfolder`: the run folder a run writes, and reading it back.
- :mod:`robocosim.sweepfolder`: the sweep folder's table, grouped.

This package imports nothing else of the project: the control laws (``controller``), the
FMUs (``fmus``), the co-simulation engine (``cosim``) and the reports (``reports``) all
build on it.
"""
