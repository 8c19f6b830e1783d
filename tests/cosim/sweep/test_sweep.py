"""Sweeps: expansion of a sweep file, runs on a 2-worker Dask LocalCluster, a failing member
that stays a row, resumption, determinism, and bad sweep files exiting 2 naming the key."""

from __future__ import annotations

import json
import math
import shutil

import numpy as np
import pandas as pd
import pytest

from cosim import scenario
from cosim import sweep as sweeps
from cosim.cli import main
from cosim.sweep.cluster import Cluster
from cosim.sweep.runner import run_sweep
from reports import write_run_report
from robocosim.runfolder import read_json, write_json

Q0 = [math.pi / 12, math.pi / 3]
SHORT = """
[set]
duration = 0.5
error_window = [0.25, 0.5]
"""
#: 2 x 2 x 2 grid on Controller I: Gamma_d = -1 is an invalid scenario, tool_mass = -1 is
#: refused by the FMU, and a task-error limit of 1 cm is exceeded at t = 0 (6 cm): diverged.
FAILING = f"""
name = "failing"
base = "controller1"
{SHORT}
[grid]
"law.Gamma_d" = [200.0, -1.0]
"plant.parameters.tool_mass" = [1.2, -1.0]
"limits.max_task_error_m" = [10.0, 0.01]
"""
RANDOM = f"""
name = "random"
bases = ["controller1", "transpose_jacobian"]
{SHORT}
[grid]
"law.Gamma_d" = [100.0, 300.0]
[random]
seed = 7
samples = 3
"initial.q" = {{plus_minus = 0.03}}
"law.K" = {{uniform = [20.0, 40.0]}}
"""
#: Columns that measure the machine, not the simulation.
TIMING = ["wall_s", "reused"]


def write(tmp_path, text, name="sweep.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def failing_run(client, tmp_path_factory):
    folder = tmp_path_factory.mktemp("failing")
    sweep = sweeps.load(write(folder, FAILING))
    return sweep, run_sweep(sweep, folder / "out", Cluster(client=client), progress=False)


# -- expansion -------------------------------------------------------------------------------

def test_members_are_bases_times_grid_times_samples_with_shared_draws(tmp_path):
    sweep = sweeps.load(write(tmp_path, RANDOM))
    assert len(sweep.members) == 2 * 2 * 3
    assert len({m.id for m in sweep.members}) == 12
    draws = [(tuple(m.varied["initial.q"]), m.varied["law.K"]) for m in sweep.members]
    assert draws[0:3] == draws[3:6] == draws[6:9] == draws[9:12]   # common random numbers
    assert len(set(draws[0:3])) == 3
    q = np.array([m.varied["initial.q"] for m in sweep.members])
    assert np.all(np.abs(q - Q0) <= 0.03) and np.ptp(q, axis=0).min() > 0
    assert all(20.0 <= m.varied["law.K"] <= 40.0 for m in sweep.members)
    assert [m.overrides["duration"] for m in sweep.members] == [0.5] * 12


def test_a_key_draws_the_same_values_whatever_other_keys_are_varied(tmp_path):
    one = sweeps.load(write(tmp_path, RANDOM))
    other = sweeps.load(write(tmp_path, RANDOM.replace(
        '"law.K" = {uniform = [20.0, 40.0]}', '"law.beta" = {log_uniform = [0.1, 1.0]}'),
        "other.toml"))
    assert [m.varied["initial.q"] for m in one.members] == \
        [m.varied["initial.q"] for m in other.members]
    assert all(0.1 <= m.varied["law.beta"] <= 1.0 for m in other.members)
    reseeded = sweeps.load(write(tmp_path, RANDOM.replace("seed = 7", "seed = 8"), "s8.toml"))
    assert [m.varied["initial.q"] for m in reseeded.members] != \
        [m.varied["initial.q"] for m in one.members]


def test_each_distribution_draws_within_its_support(tmp_path):
    path = write(tmp_path, """base = "controller1"
[random]
seed = 5
samples = 400
"law.K" = {normal = [30.0, 2.0]}
"plant.fmi_version" = {choice = ["2.0", "3.0"]}
"initial.ahat_k" = {around = [4.0, 5.0, 2.0], plus_minus = [0.5, 0.0, 1.0]}
"law.Gamma_k" = {log_uniform = [100.0, 10000.0]}
""")
    members = sweeps.load(path).members
    k = np.array([m.varied["law.K"] for m in members])
    assert abs(k.mean() - 30.0) < 0.5 and 1.7 < k.std() < 2.3
    assert {m.varied["plant.fmi_version"] for m in members} == {"2.0", "3.0"}
    ahat = np.array([m.varied["initial.ahat_k"] for m in members])
    assert np.all(np.abs(ahat - [4.0, 5.0, 2.0]) <= [0.5, 0.0, 1.0])
    assert ahat[:, 2].min() < 1.1 and ahat[:, 2].max() > 2.9
    gamma = np.log10([m.varied["law.Gamma_k"] for m in members])
    assert gamma.min() >= 2.0 and gamma.max() <= 4.0 and abs(np.median(gamma) - 3.0) < 0.15


def test_member_ids_depend_on_the_overrides_only(tmp_path):
    a = sweeps.load(write(tmp_path, RANDOM))
    b = sweeps.load(write(tmp_path, RANDOM.replace('name = "random"', 'name = "renamed"'),
                          "b.toml"))
    assert [m.id for m in a.members] == [m.id for m in b.members]
    c = sweeps.load(write(tmp_path, RANDOM.replace("[100.0, 300.0]", "[100.0, 301.0]"),
                          "c.toml"))
    assert [m.id for m in a.members][:3] == [m.id for m in c.members][:3]
    assert [m.id for m in a.members][3:6] != [m.id for m in c.members][3:6]


def test_plant_keys_the_base_leaves_at_their_defaults_may_vary(tmp_path):
    sweep = sweeps.load(write(tmp_path, 'base = "controller1"\n[grid]\n'
                                        '"plant.isolate" = [false, true]\n'))
    assert [m.overrides["plant.isolate"] for m in sweep.members] == [False, True]


def test_a_bundled_name_is_found_beside_a_folder_of_the_same_name(tmp_path, monkeypatch):
    (tmp_path / "paper_sensitivity").mkdir()        # e.g. its own --out from an earlier run
    monkeypatch.chdir(tmp_path)
    assert sweeps.locate("paper_sensitivity") == sweeps.BUNDLED_DIR / "paper_sensitivity.toml"


def test_the_bundled_paper_sensitivity_sweep_is_the_issue_s():
    sweep = sweeps.load("paper_sensitivity")
    assert sweep.grid_keys == ("law.Gamma_d",)
    assert sorted({m.label for m in sweep.members}) == ["controller1", "transpose_jacobian"]
    assert sorted({m.varied["law.Gamma_d"] for m in sweep.members}) == \
        [20.0, 50.0, 100.0, 200.0, 500.0, 1000.0]
    q = np.array([m.varied["initial.q"] for m in sweep.members])
    assert np.all(np.abs(q - Q0) <= 0.03) and np.abs(q - Q0).max() > 0.02


# -- runs ------------------------------------------------------------------------------------

def test_small_sweep_on_two_workers_keeps_a_failing_member_as_a_row(failing_run):
    sweep, result = failing_run
    table = result.table.set_index("index")
    # the 4 members with an invalid scenario are failed rows before anything is submitted
    assert len(table) == 8 and result.ran == 4 and result.reused == 0
    key = {m.index: (m.varied["law.Gamma_d"], m.varied["plant.parameters.tool_mass"],
                     m.varied["limits.max_task_error_m"]) for m in sweep.members}
    for index, (gamma, mass, limit) in key.items():
        row = table.loc[index]
        if gamma < 0:
            assert row["status"] == "failed" and "law.Gamma_d" in row["message"]
            assert pd.isna(row["folder"])
        elif mass < 0:
            assert row["status"] == "failed" and "tool_mass" in row["message"]
        elif limit < 0.05:
            assert row["status"] == "diverged" and row["diverged_at_s"] == 0.0
        else:
            assert row["status"] == "ok"
            metrics = read_json(result.folder / row["folder"] / "metrics.json")
            assert row["max_err_m"] == metrics["max_err_m"] and row["steps"] == 100
    assert result.counts() == {"ok": 1, "diverged": 1, "failed": 6}
    on_disk = pd.read_parquet(result.folder / "results.parquet")
    assert list(on_disk["status"]) == list(result.table["status"])
    assert len(pd.read_csv(result.folder / "results.csv")) == 8


def test_a_member_whose_fmu_crashes_its_worker_is_a_failed_row(client, test_fmus, tmp_path):
    crash = test_fmus["CrashAt05s"]
    path = write(tmp_path, f"""base = "controller1"
[set]
duration = 1.0                     # the test FMU segfaults in its doStep at t = 0.5 s
error_window = [0.5, 1.0]
[grid]
"plant.fmu" = ["bundled", "{crash}"]
"law.K" = [20.0, 30.0]
""")
    result = run_sweep(sweeps.load(path), tmp_path / "out", Cluster(client=client),
                       progress=False)
    crashed = result.table["plant.fmu"] == str(crash)
    assert list(result.table.loc[~crashed, "status"]) == ["ok", "ok"]
    assert list(result.table.loc[crashed, "status"]) == ["failed", "failed"]
    client.wait_for_workers(2, timeout=60)        # the nannies restart the dead workers
    assert result.table.loc[crashed, "message"].str.contains(
        "KilledWorker: .*the worker process died while running this member").all()


def test_rerun_skips_finished_members_and_reruns_a_killed_one(failing_run, client, tmp_path):
    sweep, first = failing_run
    out = tmp_path / "out"
    shutil.copytree(first.folder, out)
    ran_before = first.table.dropna(subset=["folder"])
    killed = out / ran_before["folder"].iloc[0]
    write_json(killed / "metrics.json", {"status": "incomplete"})
    kept = out / ran_before["folder"].iloc[1]
    stamp = (kept / "metrics.json").stat().st_mtime_ns
    again = run_sweep(sweep, out, Cluster(client=client), progress=False)
    # the killed run, and the 2 members the FMU refused (no run folder), run again
    assert (again.ran, again.reused) == (1 + 2, 1)
    assert read_json(killed / "metrics.json")["status"] in ("ok", "diverged", "failed")
    assert (kept / "metrics.json").stat().st_mtime_ns == stamp
    assert list(again.table["status"]) == list(first.table["status"])


def test_a_changed_base_scenario_is_not_taken_for_a_finished_member(tmp_path):
    base = tmp_path / "base.toml"
    text = (scenario.BUNDLED_DIR / "controller1.toml").read_text()
    base.write_text(text)
    path = write(tmp_path, f'base = "base.toml"\n{SHORT}\n[grid]\n"law.K" = [20.0, 30.0]\n')
    first = run_sweep(sweeps.load(path), tmp_path / "out", Cluster(workers=0), progress=False)
    assert first.ran == 2 and list(first.table["steps"]) == [100, 100]
    same = run_sweep(sweeps.load(path), tmp_path / "out", Cluster(workers=0), progress=False)
    assert (same.ran, same.reused) == (0, 2)
    base.write_text(text.replace("step = 0.005", "step = 0.01"))
    changed = run_sweep(sweeps.load(path), tmp_path / "out", Cluster(workers=0),
                        progress=False)
    assert (changed.ran, changed.reused) == (2, 0)
    assert list(changed.table["steps"]) == [50, 50]


def test_same_seed_gives_the_same_table_here_and_on_the_cluster(tmp_path, client):
    sweep = sweeps.load(write(tmp_path, RANDOM))
    serial = run_sweep(sweep, tmp_path / "a", Cluster(workers=0), progress=False).table
    again = run_sweep(sweeps.load(write(tmp_path, RANDOM, "copy.toml")), tmp_path / "b",
                      Cluster(client=client), progress=False).table
    assert (serial["status"] == "ok").all()
    pd.testing.assert_frame_equal(serial.drop(columns=TIMING), again.drop(columns=TIMING))
    other = sweeps.load(write(tmp_path, RANDOM.replace("seed = 7", "seed = 70"), "s70.toml"))
    different = run_sweep(other, tmp_path / "c", Cluster(workers=0), progress=False).table
    assert not np.allclose(different["max_err_m"], serial["max_err_m"])


def test_cli_sweep_writes_table_and_report_and_exits_1_for_a_failed_member(tmp_path, capsys):
    path = write(tmp_path, FAILING)
    code = main(["sweep", str(path), "--workers", "0", "--out", str(tmp_path / "out")])
    assert code == 1
    out = capsys.readouterr().out
    assert "8 members: 1 ok, 1 diverged, 6 failed" in out
    assert (tmp_path / "out" / "report.html").is_file()
    table = pd.read_csv(tmp_path / "out" / "results.csv")
    assert list(table.columns[:4]) == ["index", "member", "base", "law"]
    assert "diverged  failed" in out.splitlines()[0]          # the grouped table's header
    ran = [tmp_path / "out" / f for f in table["folder"].dropna()]
    assert len(ran) == 2 and not any((f / "report.html").exists() for f in ran)


def test_run_reports_gives_every_member_that_ran_its_report(tmp_path):
    path = write(tmp_path, FAILING)
    result = run_sweep(sweeps.load(path), tmp_path / "out", Cluster(workers=0),
                       progress=False, after_run=write_run_report)
    ran = [result.folder / f for f in result.table["folder"].dropna()]
    assert len(ran) == 2 and all((f / "report.html").is_file() for f in ran)
    assert result.table["message"].str.contains("write_run_report failed").sum() == 0


# -- bad sweep files -------------------------------------------------------------------------

@pytest.mark.parametrize("edit, key, expected", [
    (('name = "failing"', 'name = "failing"\ncolour = 1'), "colour", "unknown key"),
    (('[200.0, -1.0]', '200.0'), "grid.law.Gamma_d", "non-empty list"),
    (('[200.0, -1.0]', '[200.0, 200.0]'), "grid.law.Gamma_d", "twice"),
    (('"law.Gamma_d"', '"law.Gama_d"'), "law.Gama_d", "not a key of the base"),
    (('"plant.parameters.tool_mass"', '"plant.parameters.tool_colour"'),
     "plant.parameters.tool_colour", "FMU parameter"),
    (('base = "controller1"', 'base = "no_such_law"'), "base", "no bundled scenario"),
    (("[set]", "[set]\n\"plant.parameters.tool_colour\" = 1.0"),
     "plant.parameters.tool_colour", "FMU parameter"),
    (('base = "controller1"', 'base = "controller1"\nbases = ["controller2"]'), "base",
     "exactly one"),
    (("[grid]", '[random]\nseed = 1\nsamples = 2\n"law.K" = {uniform = [40.0, 20.0]}\n'
                "[grid]"), "random.law.K", "lo <= hi"),
    (("[grid]", '[random]\nseed = -1\nsamples = 2\n"law.K" = {normal = [30.0, 1.0]}\n'
                "[grid]"), "random.seed", "integer >= 0"),
    (("[grid]", '[random]\nseed = 1\nsamples = 2\n"law.K" = {gauss = [30.0, 1.0]}\n'
                "[grid]"), "random.law.K", "exactly one of"),
    (("[grid]", '[random]\nseed = 1\nsamples = 2\n"initial.q" = {around = [0.1, 0.2, 0.3], '
                'plus_minus = [0.1, 0.1]}\n[grid]'), "random.initial.q", "around has 3"),
])
def test_a_bad_sweep_file_exits_2_naming_the_key(tmp_path, capsys, edit, key, expected):
    path = write(tmp_path, FAILING.replace(*edit))
    assert main(["sweep", str(path), "--workers", "0", "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and f": {key}: " in err and expected in err
    assert not (tmp_path / "out").exists()


def test_workers_and_scheduler_together_are_refused(tmp_path, capsys):
    path = write(tmp_path, FAILING)
    code = main(["sweep", str(path), "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"])
    assert code == 2
    assert "--workers: applies to the local cluster only" in capsys.readouterr().err


def test_an_unreachable_scheduler_is_bad_input_and_nothing_is_written(tmp_path):
    from robocosim.errors import ClusterError

    sweep = sweeps.load(write(tmp_path, FAILING))
    cluster = Cluster(scheduler="tcp://127.0.0.1:9", connect_timeout_s=1.0)
    with pytest.raises(ClusterError, match="tcp://127.0.0.1:9: cannot connect"):
        run_sweep(sweep, tmp_path / "out", cluster, progress=False)
    assert not (tmp_path / "out").exists()


def test_a_folder_that_is_not_a_sweep_folder_is_refused(tmp_path, capsys):
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "notes.txt").write_text("mine")
    code = main(["sweep", str(write(tmp_path, FAILING)), "--workers", "0", "--out",
                 str(tmp_path / "out")])
    assert code == 2 and "not a sweep folder" in capsys.readouterr().err
    assert json.dumps(sorted(p.name for p in (tmp_path / "out").iterdir())) == '["notes.txt"]'
