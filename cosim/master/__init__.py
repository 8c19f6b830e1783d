"""The co-simulation master: one fixed communication step at a time.

:func:`run` runs a scenario into a run folder (:mod:`cosim.master.loop`), :func:`run_metrics`
for its metrics alone; with the plant in this process the steps run in blocks of C
(:mod:`cosim.master.native_loop`), otherwise one C cycle per step; rows are streamed by
:mod:`cosim.master.recorder` and summarised by :mod:`cosim.master.metrics`.
"""

__all__ = ["RunResult", "columns", "manifest", "run", "run_metrics"]


def __getattr__(name):
    # loaded on first use, so that the watcher process (cosim.master.watch) starts light
    if name in __all__:
        from cosim.master import loop

        return getattr(loop, name)
    raise AttributeError(name)
