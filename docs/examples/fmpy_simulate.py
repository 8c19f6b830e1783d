"""The exported controller run by fmpy.simulate_fmu with the plant in the loop (FMI 2.0 or 3.0).

    robocosim export controller1 --out out/c1 [--fmi 3.0]
    python docs/examples/fmpy_simulate.py out/c1   # prints t, x1, x2, tau1, tau2 at the end

simulate_fmu steps the controller; its step_finished callback, called after each doStep,
does the rest of the step contract: read the plant's outputs y_k, set them on the controller,
read its command u_k and step the plant with it over [t_k, t_k + h]. The controller is set
up here (initialize=False), so that the same exchange comes before its first doStep.
"""
import sys

from fmpy import extract, read_model_description, simulate_fmu
from fmpy.simulation import instantiate_fmu

Y = ["q1", "q2", "qd1", "qd2", "x1", "x2", "xd1", "xd2"]
U = ["tau1", "tau2"]


def start(path):
    md = read_model_description(path)
    fmu = instantiate_fmu(extract(path), md, "CoSimulation")
    if md.fmiVersion == "2.0":
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.get, fmu.set = fmu.getReal, fmu.setReal
    else:
        fmu.enterInitializationMode(startTime=0.0)
        fmu.get, fmu.set = fmu.getFloat64, fmu.setFloat64
    fmu.exitInitializationMode()
    return md, fmu, {v.name: v.valueReference for v in md.modelVariables}


def run(folder, stop=10.0, h=0.005):
    (md, ctrl, c), (_, plant, p) = start(f"{folder}/controller.fmu"), start(f"{folder}/plant.fmu")
    rows = []

    def exchange(t, recorder=None):
        k = round(t / h)
        y = plant.get([p[n] for n in Y])               # y_k: the plant's outputs at t_k
        ctrl.set([c[n] for n in Y], y)
        u = ctrl.get([c[n] for n in U])                # u_k, from y_k at once
        rows.append([k * h, *y, *u])
        if k < round(stop / h):
            plant.set([p[n] for n in U], u)            # held over [t_k, t_k + h]
            plant.doStep(k * h, h)
        return True                                    # then simulate_fmu steps the controller

    exchange(0.0)
    estimates = [v.name for v in md.modelVariables if v.name.startswith("ahat_")]
    result = simulate_fmu(f"{folder}/controller.fmu", fmu_instance=ctrl, initialize=False,
                          stop_time=stop, output_interval=h, step_finished=exchange,
                          output=estimates)       # theta_k: they depend on no input
    return rows, result


if __name__ == "__main__":
    t, *y, tau1, tau2 = run(sys.argv[1])[0][-1]
    print(f"t = {t:g} s: x = ({y[4]:.6f}, {y[5]:.6f}) m, tau = ({tau1:.3f}, {tau2:.3f}) N.m")
