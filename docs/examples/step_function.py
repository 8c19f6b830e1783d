"""The controller as a step function in your own loop; the plant here is the bundled arm's
Python twin (fmus.twin), standing for your robot, driver or simulator.

    python docs/examples/step_function.py        # last line: max error 9.507 mm
"""
import numpy as np

import cosim.api as rc
from fmus.twin import Planar2RTwin

ctrl = rc.controller(rc.load_scenario("controller1"))   # law, gains, trajectory, estimates
arm = Planar2RTwin()                                    # starts where controller1 says
h, worst = 0.005, 0.0
for k in range(2001):                                   # 10 s at h = 5 ms
    t = k * h
    y = arm.outputs()                                   # y_k = [q, qd, x, xd] (SI)
    u = ctrl.step(t, y)                                 # u_k; the estimates advance
    if t >= 6.0:                                        # the paper's error window
        worst = max(worst, np.linalg.norm(y[4:6] - ctrl.reference(t)[:2]))
    arm.set_inputs(tau=u)                               # held over [t_k, t_k + h]
    arm.do_step(t, h)
print(f"steps {ctrl.steps}, final estimates {np.round(ctrl.theta, 3).tolist()}")
print(f"max error {1e3 * worst:.3f} mm")
