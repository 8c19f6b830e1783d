"""Paced runs (cosim.master.pacing): absolute deadlines, lateness and compute per step,
overruns and their policy, the same bits as the unpaced run; bad [realtime] values refused.

Nothing here asserts a duration measured on the wall clock: the deadlines are checked on a
fake clock, and a real overrun is made by a plant step that sleeps 20 ms at a 5 ms period."""

from __future__ import annotations

import json

import numpy as np
import pytest

from cosim import api
from cosim.master import pacing
from robocosim.errors import ScenarioError

SHORT = {"duration": 0.2, "error_window": [0.1, 0.2]}


class FakeClock:
    """Time moves only by sleeps and by ``advance``; every reading is noted."""

    def __init__(self, t=100.0, tick=1e-7):
        self.t, self.tick, self.sleeps = t, tick, []

    def now(self):
        self.t += self.tick          # each reading takes a little time, as a real one does
        return self.t

    def sleep(self, seconds):
        self.sleeps.append(seconds)
        self.t += seconds


def test_deadlines_are_absolute_so_a_late_step_does_not_shift_later_ones():
    fake = FakeClock()
    clock = pacing.Clock(0.005, 0.0002, now=fake.now, sleep=fake.sleep)
    clock.start()
    origin = clock.origin
    starts = []
    for k in range(6):
        starts.append(clock.wait(k))
        fake.t += 0.012 if k == 1 else 0.001          # step 1 takes 2.4 periods
    assert [clock.deadline(k) for k in range(6)] == [origin + k * 0.005 for k in range(6)]
    late = [s - clock.deadline(k) for k, s in enumerate(starts)]
    assert all(x >= 0 for x in late)
    assert late[2] > 0.006 and late[3] > 0.001         # step 1's delay: 2 and 3 start at once
    assert late[4] < 1e-5 and late[5] < 1e-5           # caught up: on time again


def test_the_wait_sleeps_to_the_spin_then_spins_to_the_deadline():
    fake = FakeClock(tick=1e-6)
    clock = pacing.Clock(0.005, 0.0002, now=fake.now, sleep=fake.sleep)
    clock.start()
    start = clock.wait(1)
    assert len(fake.sleeps) == 1
    assert fake.sleeps[0] == pytest.approx(0.005 - 0.0002, abs=3e-6)
    assert clock.deadline(1) <= start < clock.deadline(1) + 2e-6


def test_a_spin_longer_than_the_period_is_held_to_the_period():
    clock = pacing.Clock(0.001, 0.05)
    assert clock.spin == 0.001


@pytest.mark.parametrize("on_overrun, in_row, verdicts", [
    ("continue", 2, [False] * 6),
    ("fail", 2, [False, False, False, False, False, True]),
    ("fail", 1, [True, False, True, False, True, True]),
])
def test_the_policy_fails_only_after_the_overruns_in_a_row(on_overrun, in_row, verdicts):
    timing = pacing.Timing(pacing.Pacing(1.0, 0.0, on_overrun, in_row), 0.005)
    late = [True, False, True, False, True, True]     # whether each step ended past the next
    got = [timing.step_ended(1.0 if over else 0.0, 0.5) for over in late]
    assert got == verdicts
    assert timing.overruns == 4 and timing.most_in_row == 2


def test_histogram_percentiles_are_within_a_bin_and_never_above_the_maximum():
    hist = pacing.Histogram()
    hist.add(np.array([10e-6] * 98 + [500e-6, 2.5e-3, np.nan]))
    assert hist.n == 100
    assert hist.percentile(50) == pytest.approx(11e-6)
    assert hist.percentile(99) == pytest.approx(501e-6)
    assert hist.percentile(100) == hist.max == 2.5e-3
    hist.add(np.array([5.0] * 200))                    # beyond the bins: the maximum
    assert hist.percentile(99) == 5.0
    assert pacing.Histogram().percentile(50) is None


def test_a_paced_run_gives_the_unpaced_runs_bits_and_records_its_timing(tmp_path):
    free = api.run(api.load_scenario("controller1", SHORT), tmp_path / "free", report=False)
    paced = api.run(api.load_scenario("controller1", {**SHORT, "realtime.factor": 1.0}),
                    tmp_path / "paced", report=False)
    a, b = paced.timeseries(), free.timeseries()
    assert list(a.columns) == list(b.columns) + ["lateness", "compute"]
    np.testing.assert_array_equal(a[b.columns].to_numpy(), b.to_numpy())
    assert (a["lateness"] >= 0).all() and (a["compute"] > 0).all()
    m = paced.metrics
    assert m["status"] == "ok" and m["realtime_factor"] == 1.0
    assert m["wall_period_s"] == 0.005 and m["overrun_policy"] == "continue"
    assert m["lateness_max_s"] == pytest.approx(a["lateness"].max())
    assert m["lateness_p50_s"] <= m["lateness_p99_s"] <= m["lateness_max_s"]
    assert m["overruns"] >= 0 and "lateness_p99_s" not in free.metrics
    units = json.loads((paced.folder / "manifest.json").read_text())["columns"]
    assert units["lateness"] == units["compute"] == "s"


def test_a_slow_step_is_an_overrun_at_its_step_and_the_run_goes_on(test_fmus, tmp_path):
    sc = api.load_scenario("controller1", {"duration": 0.6, "error_window": [0.5, 0.6],
                                           "plant.fmu": str(test_fmus["SlowStepAt05s"]),
                                           "realtime.factor": 1.0})
    result = api.run(sc, tmp_path / "run", report=False)
    df = result.timeseries()
    assert result.status == "ok" and result.metrics["rows"] == 121
    slow = df.index[df["t"] == 0.5][0]
    assert df["compute"][slow] > 0.02                   # the step from 0.5 s sleeps 20 ms
    assert df["lateness"][slow + 1] > 0.01               # so the next one starts late
    assert result.metrics["overruns"] >= 1
    assert result.metrics["lateness_max_s"] >= df["lateness"][slow + 1]


def test_the_fail_policy_stops_the_run_as_failed_at_the_overrun(test_fmus, tmp_path):
    sc = api.load_scenario("controller1", {
        "duration": 0.6, "error_window": [0.5, 0.6], "plant.fmu": str(test_fmus["SlowStepAt05s"]),
        "realtime.factor": 1.0, "realtime.on_overrun": "fail",
        "realtime.max_overruns_in_row": 1})
    result = api.run(sc, tmp_path / "run", report=False)
    m = result.metrics
    assert m["status"] == "failed"
    assert m["overrun_policy"] == "fail after 1 overruns in a row"
    assert "1 overruns in a row" in m["message"] and "ended after the next deadline" in m["message"]
    assert m["stopped_at_s"] <= 0.5 and m["rows"] == round(m["stopped_at_s"] / 0.005) + 1
    assert len(result.timeseries()) == m["rows"]


@pytest.mark.parametrize("key, value, message", [
    ("realtime.factor", 0, "realtime.factor: expected a number in [0.001, 1000], got 0"),
    ("realtime.factor", -1.0, "expected a number in [0.001, 1000], got -1.0"),
    ("realtime.factor", 1e-9, "expected a number in [0.001, 1000], got 1e-09"),
    ("realtime.factor", float("nan"), "got nan"),
    ("realtime.factor", float("inf"), "got inf"),
    ("realtime.factor", 1e4, "got 10000.0"),
    ("realtime.factor", "fast", "got the string 'fast'"),
    ("realtime.spin_s", -1e-3, "realtime.spin_s: expected a number in [0, 0.1]"),
    ("realtime.on_overrun", "panic", "realtime.on_overrun: unknown 'panic'"),
    ("realtime.max_overruns_in_row", 0, "expected an integer in [1, 1e+09], got 0"),
    ("realtime.max_overruns_in_row", 2.5, "expected an integer in [1, 1e+09], got 2.5"),
    ("realtime.fifo_priority", 100, "realtime.fifo_priority: expected an integer in [0, 99]"),
    ("realtime.speed", 1.0, "realtime.speed: unknown key"),
])
def test_bad_realtime_values_are_refused_naming_the_key(key, value, message):
    with pytest.raises(ScenarioError) as err:
        api.load_scenario("controller1", {key: value})
    assert message in str(err.value)


def test_a_scenario_without_realtime_resolves_without_the_table():
    assert "realtime" not in api.load_scenario("controller1").data
    data = api.load_scenario("controller1", {"realtime.spin_s": 0.0}).data["realtime"]
    assert data == {"spin_s": 0.0, "on_overrun": "continue", "max_overruns_in_row": 3,
                    "fifo_priority": 0}
    assert pacing.Pacing.of(api.load_scenario("controller1", {"realtime.spin_s": 0.0})) is None


def test_fifo_priority_without_the_privilege_is_refused_before_anything_is_written(
        tmp_path, monkeypatch):
    def refuse(pid, policy, param):
        raise PermissionError(1, "Operation not permitted")

    monkeypatch.setattr(pacing.os, "sched_setscheduler", refuse)
    sc = api.load_scenario("controller1", {**SHORT, "realtime.factor": 1.0,
                                           "realtime.fifo_priority": 10})
    with pytest.raises(ScenarioError, match=r"realtime.fifo_priority = 10: SCHED_FIFO "
                                            r"refused \(Operation not permitted"):
        api.run(sc, tmp_path / "run")
    assert not (tmp_path / "run").exists()


def test_a_step_ending_exactly_at_the_next_deadline_is_not_an_overrun():
    timing = pacing.Timing(pacing.Pacing(1.0, 0.0, "fail", 1), 0.005)
    assert timing.step_ended(0.010, 0.010) is False and timing.overruns == 0
    assert timing.step_ended(0.010 + 1e-12, 0.010) is True and timing.overruns == 1


@pytest.mark.parametrize("key, at, past", [
    ("realtime.factor", 0.001, 0.000999),
    ("realtime.factor", 1000.0, 1000.001),
    ("realtime.spin_s", 0.0, -1e-9),
    ("realtime.spin_s", 0.1, 0.1001),
    ("realtime.max_overruns_in_row", 1, 0),
    ("realtime.fifo_priority", 99, 100),
    ("realtime.fifo_priority", 0, -1),
])
def test_each_realtime_bound_is_accepted_at_its_value_and_refused_past_it(key, at, past):
    assert api.load_scenario("controller1", {key: at}).data["realtime"][key.split(".")[1]] == at
    with pytest.raises(ScenarioError, match=key.replace(".", r"\.") + ": expected"):
        api.load_scenario("controller1", {key: past})
