"""Sweeps: many runs of one or more base scenarios, each with some keys varied.

A sweep file is read and expanded into members by :mod:`cosim.sweep.definition` (seeded
draws: :mod:`cosim.sweep.draws`), run on Dask by :mod:`cosim.sweep.runner` on the cluster
of :mod:`cosim.sweep.cluster`. The keys are in docs/sweep-keys.md.
"""

from cosim.sweep.definition import BUNDLED_DIR, Member, Sweep, bundled_names, load, locate

__all__ = ["BUNDLED_DIR", "Member", "Sweep", "bundled_names", "load", "locate"]
