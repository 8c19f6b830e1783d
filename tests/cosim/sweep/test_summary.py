"""record = "summary": one row per member and no member folder, the same rows as "folders"
gives, here and on the cluster; a rerun reuses the rows of the same members; a member that
kills its worker fails alone; a fresh worker runs members without numba; a bad record value
is one line naming the key and the values expected."""

from __future__ import annotations

import shutil
import sys

import pandas as pd
import pytest

from cosim import scenario
from cosim import sweep as sweeps
from cosim.cli import main
from cosim.sweep import summary
from cosim.sweep.cluster import Cluster, client_for
from cosim.sweep.runner import run_sweep
from robocosim.runfolder import read_json

#: 2 bases x 3 grid points x 2 draws; Gamma_d = -1 is an invalid scenario, a task-error
#: limit of 1 cm is exceeded at t = 0: diverged.
SWEEP = """
name = "rows"
bases = ["controller1", "transpose_jacobian"]
{record}
[set]
duration = 0.5
error_window = [0.25, 0.5]
[grid]
"law.Gamma_d" = [200.0, -1.0]
"limits.max_task_error_m" = [10.0, 0.01]
[random]
seed = 3
samples = 2
"initial.q" = {{plus_minus = 0.03}}
"""
#: Columns that measure the machine or name the mode, not the simulation.
NOT_COMPARED = ["wall_s", "folder", "reused", "base_sha256"]


def write(tmp_path, text, name="sweep.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def rows(table):
    return table.drop(columns=[c for c in NOT_COMPARED if c in table])


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    """The sweep in summary mode, in this process."""
    folder = tmp_path_factory.mktemp("summary")
    sweep = sweeps.load(write(folder, SWEEP.format(record='record = "summary"')))
    return sweep, run_sweep(sweep, folder / "out", Cluster(workers=0), progress=False)


def test_summary_rows_are_the_folders_rows_and_no_member_folder(serial, tmp_path):
    sweep, result = serial
    assert sweep.record == "summary" and result.ran == 16 and result.reused == 0
    assert sorted(p.name for p in result.folder.iterdir()) == \
        ["results.csv", "results.parquet", "sweep.json", "sweep.toml"]
    assert read_json(result.folder / "sweep.json")["record"] == "summary"
    folders = run_sweep(sweep, tmp_path / "folders", Cluster(workers=0), progress=False,
                        record="folders")
    assert len(list((tmp_path / "folders" / "runs").iterdir())) == 8
    assert result.counts() == folders.counts() == {"ok": 4, "diverged": 4, "failed": 8}
    pd.testing.assert_frame_equal(rows(result.table), rows(folders.table), check_like=True)
    assert result.table["folder"].isna().all()
    on_disk = pd.read_parquet(result.folder / "results.parquet")
    assert list(on_disk["index"]) == list(range(16))
    assert len(pd.read_csv(result.folder / "results.csv")) == 16


def test_the_cluster_gives_the_same_rows(serial, client, tmp_path, monkeypatch):
    sweep, result = serial
    monkeypatch.setattr(summary, "batch_size", lambda tasks, workers: 3)
    again = run_sweep(sweep, tmp_path / "out", Cluster(client=client), progress=False)
    pd.testing.assert_frame_equal(rows(again.table), rows(result.table))


def test_a_rerun_reuses_the_rows_of_members_that_ran(serial, tmp_path):
    sweep, first = serial
    out = tmp_path / "out"
    shutil.copytree(first.folder, out)
    again = run_sweep(sweep, out, Cluster(workers=0), progress=False)
    # the 8 members with an invalid scenario never ran: they run again
    assert (again.ran, again.reused) == (8, 8)
    assert list(again.table["reused"]) == [m.varied["law.Gamma_d"] > 0 for m in sweep.members]
    pd.testing.assert_frame_equal(rows(again.table), rows(first.table))


def test_rows_left_by_a_killed_run_are_reused(serial, tmp_path):
    sweep, first = serial
    out = tmp_path / "out"
    shutil.copytree(first.folder, out)
    (out / "results.parquet").unlink()
    (out / "results").mkdir()
    first.table.iloc[:5].to_parquet(out / "results" / "part-000000.parquet")
    again = run_sweep(sweep, out, Cluster(workers=0), progress=False)
    ran_before = [i for i in range(5) if sweep.members[i].varied["law.Gamma_d"] > 0]
    assert again.reused == len(ran_before) and again.ran == 16 - len(ran_before)
    assert not (out / "results").exists()
    pd.testing.assert_frame_equal(rows(again.table), rows(first.table))


def test_a_changed_base_or_folders_table_is_not_reused(tmp_path):
    base = tmp_path / "base.toml"
    text = (scenario.BUNDLED_DIR / "controller1.toml").read_text()
    base.write_text(text)
    path = write(tmp_path, 'base = "base.toml"\nrecord = "summary"\n[set]\nduration = 0.5\n'
                           'error_window = [0.25, 0.5]\n[grid]\n"law.K" = [20.0, 30.0]\n')
    out = tmp_path / "out"
    run_sweep(sweeps.load(path), out, Cluster(workers=0), progress=False, record="folders")
    over = run_sweep(sweeps.load(path), out, Cluster(workers=0), progress=False)
    assert (over.ran, over.reused) == (2, 0)             # a folders table has no base_sha256
    same = run_sweep(sweeps.load(path), out, Cluster(workers=0), progress=False)
    assert (same.ran, same.reused) == (0, 2)
    base.write_text(text.replace("step = 0.005", "step = 0.01"))
    changed = run_sweep(sweeps.load(path), out, Cluster(workers=0), progress=False)
    assert (changed.ran, changed.reused) == (2, 0)
    assert list(changed.table["steps"]) == [50, 50]


def test_a_member_that_kills_its_worker_fails_alone(client, test_fmus, tmp_path,
                                                    monkeypatch):
    path = write(tmp_path, f"""base = "controller1"
record = "summary"
[set]
"plant.fmu" = "{test_fmus["CrashAt05s"]}"    # segfaults in its doStep at t = 0.5 s
error_window = [0.0, 0.25]
[grid]
duration = [0.25, 0.4, 1.0]
""")
    monkeypatch.setattr(summary, "batch_size", lambda tasks, workers: 3)   # one batch
    client.wait_for_workers(2, timeout=120)
    result = run_sweep(sweeps.load(path), tmp_path / "out", Cluster(client=client),
                       progress=False)
    client.wait_for_workers(2, timeout=120)       # the nannies restart the dead workers
    assert list(result.table["status"]) == ["ok", "ok", "failed"]
    assert "KilledWorker" in result.table["message"].iloc[2]
    assert list(result.table["steps"].iloc[:2]) == [50, 80]


def test_a_fresh_worker_runs_members_without_numba(tmp_path):
    path = write(tmp_path, SWEEP.format(record=""))
    sweep = sweeps.load(path)
    with client_for(Cluster(workers=1), tasks=1) as fresh:
        for record in ("summary", "folders"):
            result = run_sweep(sweep, tmp_path / record, Cluster(client=fresh),
                               progress=False, record=record)
            assert result.counts()["ok"] == 4
            loaded = fresh.run(lambda: ("cosim.master.loop" in sys.modules,
                                        "numba" in sys.modules))
            assert list(loaded.values()) == [(True, False)]


# -- bad input -------------------------------------------------------------------------------

def test_a_bad_record_value_is_one_line_naming_the_key(tmp_path, capsys):
    path = write(tmp_path, SWEEP.format(record='record = "everything"'))
    assert main(["sweep", str(path), "--workers", "0", "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("error: ")
    assert ": record: unknown 'everything'; expected one of \"folders\", \"summary\"" in err
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("record, flags, expected", [
    ("", ["--record", "rows\nonly"],
     "--record: unknown 'rows\\nonly'; expected one of \"folders\", \"summary\""),
    ("", ["--record", "summary", "--run-reports"], "--run-reports: a report per member needs"),
    ('record = "summary"', ["--run-reports"], "--run-reports: a report per member needs"),
    ("record = 1", [], ": record: expected one of \"folders\", \"summary\", got 1"),
])
def test_a_bad_record_flag_or_kind_is_one_line_naming_it(tmp_path, capsys, record, flags,
                                                         expected):
    path = write(tmp_path, SWEEP.format(record=record))
    code = main(["sweep", str(path), *flags, "--workers", "0", "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and expected in err, err
    assert not (tmp_path / "o").exists()


def test_cli_summary_writes_the_table_and_report_without_member_folders(tmp_path, capsys):
    path = write(tmp_path, SWEEP.format(record=""))
    code = main(["sweep", str(path), "--record", "summary", "--workers", "0", "--out",
                 str(tmp_path / "out")])
    assert code == 1                                   # the invalid members failed
    assert "16 members: 4 ok, 4 diverged, 8 failed" in capsys.readouterr().out
    assert (tmp_path / "out" / "report.html").is_file()
    assert not (tmp_path / "out" / "runs").exists()


@pytest.mark.parametrize("record", ["summary", "folders"])
def test_a_cluster_with_no_worker_fails_the_members_once_the_bound_has_passed(
        record, tmp_path, monkeypatch):
    """A scheduler with no worker at all: after NO_WORKER_S (here 1 s) every member is a
    failed row that says why, in both modes; the sweep ends instead of waiting forever."""
    import time

    from distributed import Client, LocalCluster

    from cosim.sweep import cluster

    monkeypatch.setattr(cluster, "NO_WORKER_S", 1.0)
    monkeypatch.setattr(cluster, "WATCH_PERIOD_S", 0.1)
    sweep = sweeps.load(write(tmp_path, SWEEP.format(record=f'record = "{record}"')))
    with LocalCluster(n_workers=0, processes=False, dashboard_address=None) as empty, \
            Client(empty) as c:
        started = time.monotonic()
        result = run_sweep(sweep, tmp_path / "out", Cluster(client=c), progress=False)
        waited = time.monotonic() - started
    table = result.table
    assert len(table) == len(sweep.members) == 16
    assert (table["status"] == "failed").all()
    valid = table["law.Gamma_d"] > 0            # the others are refused as scenarios first
    if record == "summary":                     # ... in the worker, which never came
        valid[:] = True
    assert valid.sum() >= 8
    assert table.loc[valid, "message"].str.startswith(
        "not run: the Dask cluster had no worker for 1 s").all(), table["message"].tolist()
    assert 1.0 <= waited < 60.0
    again = run_sweep(sweep, tmp_path / "out", Cluster(workers=0), progress=False)
    assert again.reused == 0 and (again.table["status"] == "ok").any()   # all run again
    assert not again.table["message"].fillna("").str.startswith("not run").any()
