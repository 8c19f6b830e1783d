"""Decimation of long time series for plotting: bounded size, peaks kept, part by part."""

from __future__ import annotations

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from reports import series


def test_extreme_rows_keep_each_buckets_minimum_and_maximum():
    rng = np.random.default_rng(3)
    y = rng.normal(size=1000)
    y[437] = 50.0
    y[901] = -50.0
    y[10:20] = np.nan
    rows = series.extreme_rows(y, 100)
    assert {437, 901} <= set(rows.tolist())
    assert rows.size <= 20 and np.all(np.isfinite(y[rows]))
    for b in range(10):
        bucket = y[100 * b:100 * (b + 1)]
        assert np.nanargmax(bucket) + 100 * b in rows and np.nanargmin(bucket) + 100 * b in rows


def test_extreme_rows_of_bucket_size_one_keep_every_finite_row():
    y = np.array([1.0, np.nan, 3.0, np.inf])
    assert series.extreme_rows(y, 1).tolist() == [0, 2]


def write_parts(folder, parts: int, rows: int):
    ts = folder / "timeseries"
    ts.mkdir(parents=True)
    for p in range(parts):
        t = 0.005 * (p * rows + np.arange(rows))
        y = np.sin(20.0 * t)                                   # ends are not extremes
        if p == parts // 2:
            y[rows // 3] = 7.0                                 # one spike in the middle part
        pq.write_table(pa.table({"t": t, "y": y, "z": -y}), ts / f"part-{p:06d}.parquet")


def test_long_run_is_decimated_to_the_point_budget_with_its_spike(tmp_path):
    write_parts(tmp_path, parts=12, rows=10_000)
    out = series.decimated(tmp_path, {"y": lambda p: p["y"]}, ["y"], max_points=2000)
    t, y = out["y"]
    assert series.row_count(tmp_path) == 120_000
    assert y.size <= 2000 + 4 * 12                 # a bucket may split at a part; part ends
    assert y.max() == 7.0 and np.all(np.diff(t) > 0)
    assert t[0] == 0.0 and np.isclose(t[-1], 0.005 * 119_999)

