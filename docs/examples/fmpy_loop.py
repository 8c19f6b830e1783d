"""The exported controller and plant in a plain fmpy loop that follows the step contract.

    robocosim export controller1 --out out/c1
    python docs/examples/fmpy_loop.py out/c1      # prints t, x1, x2, tau1, tau2 at the end
"""
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

Y = ["q1", "q2", "qd1", "qd2", "x1", "x2", "xd1", "xd2"]


def start(path):
    md = read_model_description(path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(path),
                    modelIdentifier=md.coSimulation.modelIdentifier)
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    return fmu, {v.name: v.valueReference for v in md.modelVariables}


def run(folder, steps=2000, h=0.005):
    (ctrl, c), (plant, p) = start(f"{folder}/controller.fmu"), start(f"{folder}/plant.fmu")
    rows = []
    for k in range(steps + 1):
        y = plant.getReal([p[n] for n in Y])          # y_k: the plant's outputs at t_k
        ctrl.setReal([c[n] for n in Y], y)           # the controller's inputs
        u = ctrl.getReal([c["tau1"], c["tau2"]])     # u_k, computed from y_k at once
        rows.append([k * h, *y, *u])
        if k < steps:
            plant.setReal([p["tau1"], p["tau2"]], u)  # held over [t_k, t_k + h]
            plant.doStep(k * h, h)                    # both advance from t_k
            ctrl.doStep(k * h, h)                     # (the estimates, from y_k)
    return rows


if __name__ == "__main__":
    t, *y, tau1, tau2 = run(sys.argv[1])[-1]
    print(f"t = {t:g} s: x = ({y[4]:.6f}, {y[5]:.6f}) m, tau = ({tau1:.3f}, {tau2:.3f}) N.m")
