"""The task-error limit of a run, relative to the task unless the scenario sets one.

A run whose |x - x_d| grows to metres has failed at its task whatever else it did, and an
absolute default cannot know the task's scale. So by default the limit is
:data:`RELATIVE` times the task's size: the larger of the initial error |x(t_0) -
x_d(t_0)| (measured by the plant) and the trajectory's extent (the diameter of a circle,
|goal - start| of a move), and at least :data:`SMALLEST_SIZE`. For the paper's circle of
radius 0.3 m, started 6 cm off, that is 5 x 0.6 m = 3 m, far above any error of the paper's
runs (the largest, Controller II's before it diverges, is 0.23 m).
"""

from __future__ import annotations

import numpy as np

from cosim.scenario import Scenario

RELATIVE = 5.0
SMALLEST_SIZE = 0.1          # m


def task_error_limit(scenario: Scenario, x0: np.ndarray) -> tuple[float, str | None]:
    """(limit in m, how it was found or None when the scenario set it); ``x0`` is the task
    position the plant gives at t_0 (SI)."""
    given = scenario.data["limits"].get("max_task_error_m")
    if given is not None:
        return float(given), None
    m_pos = scenario.model.m_pos
    e0 = float(np.linalg.norm(np.asarray(x0)[:m_pos] - scenario.trajectory.sample(
        scenario.start_time)[0, :m_pos]))
    size, what = max((e0, "the initial error"),
                     (scenario.trajectory.extent(), "the trajectory's extent"),
                     (SMALLEST_SIZE, "the smallest task size"))
    return RELATIVE * size, f"{RELATIVE:g} x {what}, {size:.3g} m"
