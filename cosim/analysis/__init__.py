"""The linear certainty-equivalence picture held against a run.

:func:`analyze` predicts a run's loop with the linear models of :mod:`controller.linear`
(:mod:`cosim.analysis.prediction`), runs its exact-parameter companion, fits the decay rate
of the transient (:mod:`cosim.analysis.ratefit`) and says in sentences where the linear
picture fails (:mod:`cosim.analysis.notes`); :mod:`cosim.analysis.compare` ties them together.
"""

from cosim.analysis.compare import analyze, load_run_scenario, servo_of, true_parameters

__all__ = ["analyze", "load_run_scenario", "servo_of", "true_parameters"]
