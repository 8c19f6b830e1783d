"""The bundled plant FMU stepped with fmpy against `robocosim serve` (docs/serve.md).

    robocosim serve controller1 --udp 127.0.0.1:9000 &
    python docs/examples/serve_client.py --udp 127.0.0.1:9000   # last line: max error 9.507 mm

Per step k: read y_k from the plant, send (k, t_k, y_k), set the reply's u_k and step the
plant over [t_k, t_k + h], u_k held. With --realtime, step k starts at its wall-clock deadline
k h; a reply that has not come --budget after it is a deadline miss: the last command is held.
"""
import argparse
import math
import socket
import struct
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

Y = ["q1", "q2", "qd1", "qd2", "x1", "x2", "xd1", "xd2"]
H, STEPS, WINDOW = 0.005, 2000, (6.0, 10.0)                      # controller1's 10 s
START = {"q1_start": math.pi / 12, "q2_start": math.pi / 3, "qd1_start": 0.0, "qd2_start": 0.0}
CENTER, RADIUS, OMEGA = (1.6754, 3.9950), 0.3, math.pi            # its circle x_d(t)
REQUEST, REPLY = struct.Struct("<4sHHQd8d"), struct.Struct("<4sHHQ2di")


def open_plant(path):
    md = read_model_description(path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(path),
                    modelIdentifier=md.coSimulation.modelIdentifier)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu.instantiate()
    fmu.setInteger([vr["input_mode"]], [0])                      # torque input
    fmu.setReal([vr[name] for name in START], list(START.values()))
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    return fmu, [vr[n] for n in Y], [vr["tau1"], vr["tau2"]]


def exchange(sock, server, k, t, y, until):
    """The reply (u, status) to request k, or None if it has not come by ``until``."""
    sock.sendto(REQUEST.pack(b"RCSV", 1, 1, k, t, *y), server)
    while (left := until - time.monotonic()) > 0:
        sock.settimeout(left)
        try:
            _, _, _, seq, u1, u2, status = REPLY.unpack(sock.recv(REPLY.size + 1))
        except (socket.timeout, struct.error):                 # late, or not a reply
            continue
        if seq == k:                                           # an older reply is stale
            return (u1, u2), status
    return None


def run(server, fmu_path, steps=STEPS, realtime=False, budget=0.5 * H):
    fmu, outputs, inputs = open_plant(fmu_path)
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    u, worst, misses, rtts, start = (0.0, 0.0), 0.0, [], [], time.monotonic()
    for k in range(steps + 1):
        t, due = k * H, start + k * H
        while realtime and time.monotonic() < due:
            time.sleep(max(0.0, due - time.monotonic() - 2e-4))
        y = fmu.getReal(outputs)
        sent = time.monotonic()
        reply = exchange(sock, server, k, t, y, (due if realtime else sent) +
                         (budget if realtime else 1.0))
        if reply is None and not realtime:
            raise SystemExit(f"no reply from {server[0]}:{server[1]} to request {k} in 1 s")
        if reply is None:
            misses.append(k)                                    # the last u is held
        elif reply[1] != 0:
            raise SystemExit(f"the controller stopped at t = {t:g} s: status {reply[1]}")
        else:
            u, _ = reply
            rtts.append(time.monotonic() - sent)
        a = OMEGA * t
        err = math.hypot(y[4] - CENTER[0] - RADIUS * math.cos(a),
                         y[5] - CENTER[1] - RADIUS * math.sin(a))
        if WINDOW[0] - 1e-9 <= t <= WINDOW[1] + 1e-9:
            worst = max(worst, err)
        if k < steps:
            fmu.setReal(inputs, list(u))
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=H)
    return worst, misses, sorted(rtts)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--udp", required=True, metavar="HOST:PORT", help="the running service")
    p.add_argument("--fmu", help="the plant FMU (default: the bundled one, built if needed)")
    p.add_argument("--steps", type=int, default=STEPS, help="steps of h = 5 ms (default 2000)")
    p.add_argument("--realtime", action="store_true", help="step on the wall clock")
    p.add_argument("--budget", type=float, default=0.5 * H, help="reply deadline after the "
                   "step's start with --realtime (s, default h / 2)")
    args = p.parse_args()
    host, _, port = args.udp.rpartition(":")
    if args.fmu is None:
        from fmus.bundled import ensure_bundled                  # robocosim's bundled plant
        args.fmu = str(ensure_bundled("2.0"))
    worst, misses, rtts = run((host, int(port)), args.fmu, args.steps, args.realtime,
                              args.budget)
    p50, p99 = (rtts[int(q * (len(rtts) - 1))] * 1e6 for q in (0.5, 0.99)) if rtts else (0, 0)
    print(f"steps {args.steps}, deadline misses {len(misses)}"
          + (f" (first at step {misses[0]})" if misses else "")
          + f", round trip p50 {p50:.0f} us, p99 {p99:.0f} us")
    print(f"max error {1e3 * worst:.3f} mm")


if __name__ == "__main__":
    main()
