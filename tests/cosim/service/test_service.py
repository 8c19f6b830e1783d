"""The controller as a UDP service, on 127.0.0.1 only: one reply and one recorded row per
request; malformed, duplicate, out-of-order and foreign datagrams counted and dropped; the
silence policy; the end of a session; a busy port and bad addresses refused. Every wait is
bounded (replies within seconds, sessions by serve.end_after_s)."""

from __future__ import annotations

import json
import socket
import struct

import numpy as np
import pytest

from cosim import api
from cosim.cli import main
from cosim.service import Controller, packets, serve
from robocosim.errors import ScenarioError, ServiceError
from tests.cosim.service.conftest import Y, Served

#: Short sessions: a silence of 0.5 s ends one.
QUICK = {"serve.timeout_s": 0.1, "serve.end_after_s": 0.5}
#: Sessions where a test waits 0.3 s for a reply that must not come (none from the timeout).
PATIENT = {"serve.timeout_s": 1.0, "serve.end_after_s": 1.2}


@pytest.fixture(scope="module")
def measured(reference_runs):
    """t and y of robocosim's controller1 run, the requests a faithful plant would send."""
    df = reference_runs("controller1").timeseries()
    return df["t"].to_numpy(), df[Y].to_numpy()


def _bad_requests(y0) -> dict[str, list[bytes]]:
    good = packets.request(1, 0.0, y0)

    def edit(offset, fmt, value):
        data = bytearray(good)
        struct.pack_into(fmt, data, offset, value)
        return bytes(data)
    return {"size": [b"", b"x", good[:-1], good + b"\0", b"\0" * 65507],
            "magic": [edit(0, "<4s", b"HTTP")], "version": [edit(4, "<H", 9)],
            "kind": [edit(6, "<H", 2)],
            "non_finite": [edit(16, "<d", float("nan")), edit(24, "<d", float("inf")),
                           edit(80, "<d", float("-inf"))]}


def test_malformed_requests_are_counted_and_dropped_never_answered(measured, tmp_path):
    t, y = measured
    sc = api.load_scenario("controller1", QUICK)
    bad = _bad_requests(y[0])
    with Served(sc, tmp_path / "s") as s:
        for items in bad.values():                  # before the session starts
            for data in items:
                s.client.send(data)
        assert s.client.ask(0, t[0], y[0])[0] == 0
        for items in bad.values():                  # and during it
            for data in items:
                s.client.send(data)
        seq, u, status = s.client.ask(1, t[1], y[1])
        assert (seq, status) == (1, 0)              # the first reply after them: none to them
        result = s.finish()
    dropped = result.metrics["dropped"]
    assert {k: dropped[k] for k in bad} == {k: 2 * len(v) for k, v in bad.items()}
    assert result.metrics["requests_received"] == 2 + 2 * sum(map(len, bad.values()))
    assert result.metrics["rows"] == 2 and result.status == "failed"
    log = (result.folder / "service.log").read_text()
    assert log.count(": size") == 10 and "non_finite" in log


def test_duplicate_and_older_requests_are_ignored_by_sequence_number(measured, tmp_path):
    t, y = measured
    with Served(api.load_scenario("controller1", PATIENT), tmp_path / "s") as s:
        first = s.client.ask(10, t[0], y[0])
        assert s.client.ask(10, t[0], y[0], timeout=0.3) is None      # duplicate
        assert s.client.ask(9, t[1], y[5], timeout=0.3) is None       # older
        second = s.client.ask(12, t[1], y[1])
        result = s.finish()
    ctrl = Controller(api.load_scenario("controller1"))
    assert first[0] == 10 and np.array_equal(first[1], ctrl.step(t[0], y[0]))
    assert second[0] == 12 and np.array_equal(second[1], ctrl.step(t[1], y[1]))
    assert result.metrics["dropped"]["duplicate"] == 1
    assert result.metrics["dropped"]["out_of_order"] == 1
    assert result.timeseries()["seq"].tolist() == [10.0, 12.0]


def test_a_second_sender_is_dropped_as_foreign(measured, tmp_path):
    t, y = measured
    other = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    other.settimeout(0.3)
    try:
        with Served(api.load_scenario("controller1", PATIENT), tmp_path / "s") as s:
            assert s.client.ask(0, t[0], y[0])[0] == 0
            other.sendto(packets.request(1, t[1], y[1]), s.address)
            with pytest.raises(socket.timeout):
                other.recv(100)
            assert s.client.ask(1, t[1], y[1])[0] == 1
            result = s.finish()
    finally:
        other.close()
    assert result.metrics["dropped"]["foreign"] == 1 and result.metrics["rows"] == 2


@pytest.mark.parametrize("policy", ["hold", "zero"])
def test_a_silence_sends_the_held_or_zero_command_once_then_ends_the_session(
        policy, measured, tmp_path):
    t, y = measured
    sc = api.load_scenario("controller1", {**QUICK, "serve.on_silence": policy})
    with Served(sc, tmp_path / "s") as s:
        s.client.ask(0, t[0], y[0])
        _, last, _ = s.client.ask(1, t[1], y[1])
        seq, u, status = s.client.reply(timeout=5.0)        # after serve.timeout_s
        assert s.client.reply(timeout=0.2) is None           # once per silence
        result = s.finish()
    assert (seq, status) == (1, packets.SILENCE)
    np.testing.assert_array_equal(u, last if policy == "hold" else np.zeros(2))
    assert np.abs(last).min() > 0
    m = result.metrics
    assert m["status"] == "failed" and m["silences"] == 1
    assert m["message"] == "the client sent no request for serve.end_after_s = 0.5 s " \
                           "(after seq 1)"
    assert m["stopped_at_s"] == t[1] and m["longest_silence_s"] >= 0.5
    assert "sent the " + ("held" if policy == "hold" else "zero") in \
        (result.folder / "service.log").read_text()


def test_a_whole_session_is_the_run_to_the_bit_and_ends_at_the_end_time(measured,
                                                                        reference_runs,
                                                                        tmp_path):
    t, y = measured
    with Served(api.load_scenario("controller1"), tmp_path / "s") as s:
        replies = [s.client.ask(k, t[k], y[k]) for k in range(len(t))]
        result = s.finish()
        assert s.client.ask(len(t), t[-1] + 0.005, y[-1], timeout=0.3) is None
    run = reference_runs("controller1")
    want = run.timeseries()
    assert [r[0] for r in replies] == list(range(len(t))) and {r[2] for r in replies} == {0}
    np.testing.assert_array_equal(np.array([r[1] for r in replies]),
                                  want[["tau1", "tau2"]].to_numpy())
    got = result.timeseries()
    assert list(got.columns) == list(want.columns) + ["seq", "received", "compute"]
    np.testing.assert_array_equal(got[want.columns].to_numpy(), want.to_numpy())
    assert result.status == "ok" and result.metrics["steps"] == run.metrics["steps"]
    for key in ("max_err_m", "rms_err_m", "peak_abs_tau_Nm", "final_ahat_k", "final_ahat_d",
                "min_abs_det_Jhat", "rows"):
        assert result.metrics[key] == run.metrics[key], key
    assert (got["compute"] > 0).all() and got["received"].is_monotonic_increasing
    manifest = json.loads((result.folder / "manifest.json").read_text())
    assert manifest["status"] == "ok" and manifest["service"]["request_bytes"] == 88


def test_the_step_the_law_refuses_is_answered_with_its_status_and_ends_the_session(
        reference_runs, tmp_path):
    run = reference_runs("controller2")
    want = run.timeseries()
    with Served(api.load_scenario("controller2"), tmp_path / "s") as s:
        replies = [s.client.ask(k, t, yk) for k, (t, yk) in
                   enumerate(zip(want["t"], want[Y].to_numpy()))]
        result = s.finish()
    seq, u, status = replies[-1]
    assert status == want["status"].iloc[-1] != 0 and np.array_equal(u, np.zeros(2))
    assert {r[2] for r in replies[:-1]} == {0}
    assert result.status == "diverged" and result.metrics["diverged_at_s"] == 0.085
    np.testing.assert_array_equal(result.timeseries()[want.columns].to_numpy(),
                                  want.to_numpy())


def test_the_report_is_written_from_a_served_session(measured, tmp_path):
    t, y = measured
    with Served(api.load_scenario("controller1", QUICK), tmp_path / "s") as s:
        for k in range(40):
            s.client.ask(k, t[k], y[k])
        result = s.finish()
    assert main(["report", str(result.folder)]) == 0
    page = (result.folder / "report.html").read_text()
    assert "fig-timing" in page and "served" in page


def test_a_busy_port_is_refused_before_anything_is_written(tmp_path):
    taken = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    taken.bind(("127.0.0.1", 0))
    try:
        port = taken.getsockname()[1]
        with pytest.raises(ServiceError, match=f"--udp 127.0.0.1:{port}: cannot bind: the "
                                               f"address is in use"):
            serve(api.load_scenario("controller1"), f"127.0.0.1:{port}", tmp_path / "s")
    finally:
        taken.close()
    assert not (tmp_path / "s").exists()


@pytest.mark.parametrize("udp, message", [
    ("127.0.0.1", "--udp 127.0.0.1: expected HOST:PORT"),
    (":9000", "--udp :9000: expected HOST:PORT"),
    ("127.0.0.1:", "expected a PORT from 0 to 65535, got ''"),
    ("127.0.0.1:65536", "expected a PORT from 0 to 65535, got '65536'"),
    ("127.0.0.1:-1", "expected a PORT from 0 to 65535, got '-1'"),
    ("127.0.0.1:9e3", "got '9e3'"),
    ("127.0.0.1:٩٠٠٠", "expected a PORT from 0 to 65535"),
    ("256.0.0.1:9000", "expected an IPv4 address or localhost as HOST, got '256.0.0.1'"),
    ("example.com:9000", "got 'example.com'"),
    ("[::1]:9000", "got '[::1]'"),
])
def test_a_bad_address_is_one_error_line_and_writes_nothing(udp, message, tmp_path, capsys):
    out = tmp_path / "s"
    assert main(["serve", "controller1", "--udp", udp, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1 and message in err
    assert not out.exists()


@pytest.mark.parametrize("sets, message", [
    (["serve.timeout_s=0"], "serve.timeout_s: expected a number in (0, 3600], got 0"),
    (["serve.timeout_s=nan"], "got nan"),
    (["serve.on_silence=brake"], "serve.on_silence: unknown 'brake'"),
    (["serve.timeout_s=2", "serve.end_after_s=1"],
     "serve.end_after_s: expected more than serve.timeout_s = 2 s, got 1 s"),
    (["serve.port=9000"], "serve.port: unknown key"),
])
def test_bad_serve_keys_are_refused_before_anything_is_written(sets, message, tmp_path,
                                                               capsys):
    out = tmp_path / "s"
    argv = ["serve", "controller1", "--udp", "127.0.0.1:0", "--out", str(out)]
    for item in sets:
        argv += ["--set", item]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1 and message in err
    assert not out.exists()


def test_bad_serve_keys_raise_scenario_errors_in_the_api(tmp_path):
    sc = api.load_scenario("controller1", {"serve.timeout_s": 1.0, "serve.end_after_s": 1.0})
    with pytest.raises(ScenarioError, match="serve.end_after_s"):
        serve(sc, "127.0.0.1:0", tmp_path / "s")


def test_serving_under_sched_fifo_without_the_privilege_is_refused(tmp_path, monkeypatch):
    from cosim.master import pacing

    def refuse(pid, policy, param):
        raise PermissionError(1, "Operation not permitted")

    monkeypatch.setattr(pacing.os, "sched_setscheduler", refuse)
    sc = api.load_scenario("controller1", {"serve.fifo_priority": 5})
    with pytest.raises(ScenarioError, match=r"serve.fifo_priority = 5: SCHED_FIFO refused"):
        serve(sc, "127.0.0.1:0", tmp_path / "s")
    assert not (tmp_path / "s").exists()


def test_analyze_refuses_a_served_session_of_a_vendor_plant_with_one_line(measured, tmp_path,
                                                                         capsys):
    from robocosim import runfolder

    t, y = measured
    with Served(api.load_scenario("controller1", QUICK), tmp_path / "s") as s:
        s.client.ask(0, t[0], y[0])
        result = s.finish()
    scenario = result.folder / "scenario.toml"
    scenario.write_text(scenario.read_text().replace('fmu = "bundled"', 'fmu = "vendor.fmu"'))
    assert runfolder.RunFolder(result.folder).manifest["fmu"] is None
    assert main(["analyze", str(result.folder)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "a served session" in err and err.count("\n") == 1


def test_a_time_too_large_for_the_reference_ends_the_session_as_diverged_not_a_crash(
        measured, tmp_path):
    t, y = measured
    with Served(api.load_scenario("controller1", QUICK), tmp_path / "s") as s:
        assert s.client.ask(0, t[0], y[0])[2] == 0
        seq, u, status = s.client.ask(1, 1.7e308, y[1])
        result = s.finish()
    assert (seq, status) == (1, 1) and np.array_equal(u, np.zeros(2))
    assert result.status == "diverged"
    assert result.metrics["message"] == "non-finite command or estimate"


@pytest.mark.parametrize("key, at, past", [
    ("serve.timeout_s", 3600.0, 3600.001),
    ("serve.end_after_s", 86400.0, 86400.001),
    ("serve.fifo_priority", 99, 100),
    ("serve.fifo_priority", 0, -1),
])
def test_each_serve_bound_is_accepted_at_its_value_and_refused_past_it(key, at, past):
    assert api.load_scenario("controller1", {key: at}).data["serve"][key.split(".")[1]] == at
    with pytest.raises(ScenarioError, match=key.replace(".", r"\.") + ": expected"):
        api.load_scenario("controller1", {key: past})


@pytest.mark.parametrize("udp, want", [("127.0.0.1:0", ("127.0.0.1", 0)),
                                       ("127.0.0.1:65535", ("127.0.0.1", 65535)),
                                       ("localhost:9000", ("127.0.0.1", 9000)),
                                       ("0.0.0.0:1", ("0.0.0.0", 1))])
def test_addresses_at_the_bounds_are_accepted(udp, want):
    from cosim.service import address

    assert address.parse(udp) == want


def test_a_sigterm_during_a_step_ends_the_session_after_that_steps_row_is_kept(
        measured, tmp_path, monkeypatch):
    """The signal comes inside the third step, before its reply is sent: the client still
    gets that reply and the folder its row; the session then ends as terminated."""
    import os
    import signal
    import threading

    from cosim.cli.serve import _terminated
    from cosim.service import server

    t, y = measured
    step_into, calls = Controller.step_into, []

    def signalled(self, *args):
        status = step_into(self, *args)
        calls.append(status)
        if len(calls) == 3:
            os.kill(os.getpid(), signal.SIGTERM)   # its handler runs at the next bytecode
        return status
    monkeypatch.setattr(Controller, "step_into", signalled)
    replies, address = [], threading.Event()
    box = {}

    def on_ready(service):
        box["port"] = int(service.address.rsplit(":", 1)[1])
        address.set()

    def ask():
        from tests.cosim.service.conftest import Client
        assert address.wait(60)
        c = Client(("127.0.0.1", box["port"]))
        try:
            for k in range(5):
                got = c.ask(k, t[k], y[k], timeout=1.0)
                if got is None:
                    break
                replies.append(got[0])
        finally:
            c.close()
    asker = threading.Thread(target=ask, daemon=True)
    asker.start()
    previous = signal.signal(signal.SIGTERM, _terminated)
    try:
        result = server.serve(api.load_scenario("controller1", PATIENT), "127.0.0.1:0",
                              tmp_path / "s", on_ready=on_ready)
    finally:
        signal.signal(signal.SIGTERM, previous)
    asker.join(30)
    assert signal.getsignal(signal.SIGTERM) is previous
    m = result.metrics
    assert (m["status"], m["message"]) == ("failed", "terminated (SIGTERM)")
    assert replies == [0, 1, 2] and m["rows"] == 3 and m["stopped_at_s"] == t[2]
    assert result.timeseries()["seq"].tolist() == [0.0, 1.0, 2.0]
