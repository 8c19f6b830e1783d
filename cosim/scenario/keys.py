"""Every key of a scenario file, declared once: the validator reads through these, and
docs/scenario-keys.md is generated from them (with the laws' gains of
:mod:`controller.laws.gains` and the trajectory fields of :mod:`controller.trajectories`).
"""

from __future__ import annotations

from controller import laws
from robocosim.keys import Key, Number, Numbers, OneOf, PlainName, Table, Text

#: The scenario's name: one component of a path, since it names the default run folder.
NAME = Key("name", PlainName(), "the scenario's name; names the default run folder runs/NAME "
           "(write elsewhere with --out)", default=None, default_text="the file name")

#: Top-level keys (the tables [plant], [law], [trajectory], [initial], [limits] included).
TOP: tuple[Key, ...] = (
    NAME,
    Key("description", Text(), "one line for the report", default=""),
    Key("robot", Text(), "the robot model the law is written for: a bare name is a bundled "
        "robot (planar2r, elbow3r); a path (holding a /, or starting with . or ~) is a "
        "folder robocosim robot derive wrote, relative to this file (./NAME for one next to "
        "it); a bare name that is also such a folder is refused as ambiguous",
        default="planar2r"),
    Key("duration", Number(positive=True), "length of the run; a whole number of steps", "s"),
    Key("step", Number(positive=True), "communication (sampling) period h; a whole multiple "
        "of the FMU's solver_step", "s", default=0.005),
    Key("start_time", Number(), "t_0, the time of the first row", "s", default=0.0),
    Key("error_window", Numbers(2), "[start, end] of the error metrics, within the run", "s",
        default=None, default_text="the last 40 % of the run"),
    Key("plant", Table("plant keys"), "the plant FMU, its port map and parameters",
        default={}),
    Key("law", Table("law keys"), "the control law and its gains"),
    Key("trajectory", Table("trajectory keys"), "the desired task-space trajectory"),
    Key("initial", Table("initial-state keys"), "the initial state and estimates"),
    Key("limits", Table("limit keys"), "divergence thresholds", default={}),
    Key("realtime", Table("real-time keys"), "pace the run to the wall clock "
        "(`robocosim run --realtime`); absent: as fast as it can", default={}),
    Key("serve", Table("service keys"), "the controller as a UDP service "
        "(`robocosim serve`)", default={}),
    Key("max_data_bytes", Number(positive=True), "refuse to start a run whose time series "
        "would take more than this (estimated as rows x columns x 8 bytes, an upper bound); "
        "a run larger than its disk's free space is refused too", "B", default=2.0e9),
)

PLANT_INTERFACES = ("auto", "CoSimulation", "ModelExchange")

#: Keys of [plant].
PLANT: tuple[Key, ...] = (
    Key("fmu", Text(), '"bundled" or the path of a plant FMU (relative to the scenario '
        "file)", default="bundled"),
    Key("fmi_version", Text(("2.0", "3.0")), "which build of the bundled plant", default="2.0"),
    Key("ports", Text(), '"bundled" or the path of a port map (relative to the scenario '
        "file)", default="bundled"),
    Key("interface", Text(PLANT_INTERFACES), "the FMU interface to use; auto takes "
        "Co-Simulation when the FMU has it", default=None, default_text='"auto"'),
    Key("isolate", OneOf((True, False, "auto")), "run the FMU in a worker process, so that "
        "a crash of its binary ends the run as failed instead of ending robocosim; auto: in "
        "this process only an FMU robocosim built itself (its SHA-256 in the build record), "
        "every other one in a worker", default="auto"),
    Key("step_timeout_s", Number(positive=True, maximum=86400.0), "longest wait for one call "
        "of an isolated FMU (a step, a read, its instantiation); beyond it the worker is "
        "stopped and the run ends as failed", "s", default=60.0),
    Key("parameters", Table("FMU parameter values (numbers or booleans)"), "FMU parameter "
        "values by variable name, in SI units, e.g. tool_mass = 1.5 (kg); one the FMU declares "
        "in other units is converted as the port map's [parameter_units] says, and refused "
        "without it", "SI", default={}),
)

#: Keys of [initial]; sizes from the robot model (n joints, p_d and p_k parameters).
INITIAL: tuple[Key, ...] = (
    Key("q", Numbers("n"), "joint angles at t_0", "rad"),
    Key("qd", Numbers("n"), "joint velocities at t_0", "rad/s", default=None,
        default_text="zeros"),
    Key("ahat_d", Numbers("p_d"), "dynamic estimates ahat_d(0) (torque laws only)",
        "robot's a_d units", default=None, default_text="zeros"),
    Key("ahat_k", Numbers("p_k"), "kinematic estimates ahat_k(0)", "m"),
)

#: Keys of [limits]: beyond any of them the run ends as diverged.
LIMITS: tuple[Key, ...] = (
    Key("max_task_error_m", Number(positive=True), "|x - x_d| beyond which the run has "
        "diverged; by default relative to the task", "m", default=None,
        default_text="5 x the largest of |x(t_0) - x_d(t_0)|, the trajectory's extent and "
                     "0.1 m"),
    Key("max_joint_speed_rad_s", Number(positive=True), "|qd_i| beyond which the run has "
        "diverged", "rad/s", default=1000.0),
    Key("max_abs_command", Number(positive=True), "|u_i| beyond which the run has diverged "
        "(never sent to the plant)", "N.m or rad/s", default=1.0e6),
)

#: Keys of [realtime] (:mod:`cosim.master.pacing`): step k starts at the wall-clock deadline
#: t_wall0 + k h / factor; an overrun is a step whose work ends after the next deadline.
REALTIME_FACTOR = Key("factor", Number(minimum=0.001, maximum=1000.0), "simulated seconds "
                      "per wall-clock second: 1 real time, 0.5 half speed (--realtime "
                      "[FACTOR]); absent: the run is not paced", "1", default=None,
                      default_text="none (not paced)")
REALTIME: tuple[Key, ...] = (
    REALTIME_FACTOR,
    Key("spin_s", Number(minimum=0.0, maximum=0.1), "busy-wait this long before each deadline "
        "instead of sleeping up to it (a sleep wakes late); at most the wall period", "s",
        default=0.0002),
    Key("on_overrun", Text(("continue", "fail")), "continue: overruns are counted; fail: "
        "the run stops as failed after max_overruns_in_row overruns in a row",
        default="continue"),
    Key("max_overruns_in_row", Number(integer=True, minimum=1, maximum=1.0e9), "overruns in "
        "a row that fail the run (on_overrun = \"fail\")", default=3),
    Key("fifo_priority", Number(integer=True, minimum=0, maximum=99), "run the paced loop "
        "under SCHED_FIFO at this priority (Linux; needs CAP_SYS_NICE, refused otherwise); "
        "0: the normal scheduler", default=0),
)

#: Keys of [serve] (:mod:`cosim.service`; docs/serve.md).
SERVE: tuple[Key, ...] = (
    Key("timeout_s", Number(positive=True, maximum=3600.0), "a silence of the client longer "
        "than this, once the session has started, is a timeout: the service sends it the "
        "on_silence command once, with status 16", "s", default=0.1),
    Key("on_silence", Text(("hold", "zero")), "the command sent on a timeout: hold the last "
        "one, or zero", default="zero"),
    Key("end_after_s", Number(positive=True, maximum=86400.0), "a silence this long, once the "
        "session has started, ends it as failed", "s", default=10.0),
    Key("fifo_priority", Number(integer=True, minimum=0, maximum=99), "serve under "
        "SCHED_FIFO at this priority (Linux; needs CAP_SYS_NICE, refused otherwise); 0: the "
        "normal scheduler", default=0),
)

LAW_NAME = Key("name", Text(tuple(laws.LAWS)), "the control law (its gains: below)")

#: Keys holding file paths: relative to the scenario file in it, to the current folder when
#: they come as overrides (``--set plant.fmu=my.fmu``).
PATH_KEYS = ("plant.fmu", "plant.ports")
