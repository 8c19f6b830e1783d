"""The co-simulation master: one fixed communication step at a time.

:func:`run` runs a scenario into a run folder (:mod:`cosim.master.loop`); the per-step work
on the controller side is the compiled :mod:`cosim.master.cycle`; rows are streamed by
:mod:`cosim.master.recorder` and summarised by :mod:`cosim.master.metrics`.
"""

from cosim.master.loop import RunResult, columns, manifest, run

__all__ = ["RunResult", "columns", "manifest", "run"]
