"""Streaming the time series of a run to disk while it runs.

Rows accumulate in one preallocated float64 block; each full block (or, during long runs,
whatever accumulated in the last ``flush_seconds``) becomes one Parquet file
``timeseries/part-NNNNNN.parquet``, written under a hidden name and renamed into place, so
that a run killed at any moment leaves only complete files. The folder reads back in one
line: ``pandas.read_parquet(run / "timeseries")``. Memory stays flat however long the run.
:class:`NullRecorder` has the same block and drops its rows (a run for its metrics alone).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

INTEGER_COLUMNS = {"step", "status", "projected"}


class Recorder:
    """Writes blocks of rows with the given columns (name -> unit) into ``folder``."""

    def __init__(self, folder: Path, columns: dict[str, str], rows: int = 8192):
        import pyarrow as pa       # here: a run for its metrics alone (a sweep's) needs none

        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.columns = list(columns)
        self.block = np.zeros((rows, len(columns)))
        fields = [pa.field(name, pa.int64() if name in INTEGER_COLUMNS else pa.float64(),
                           metadata={"unit": unit}) for name, unit in columns.items()]
        self.schema = pa.schema(fields)
        self.parts = 0
        self.rows_written = 0

    @staticmethod
    def _column(values: np.ndarray, kind) -> pa.Array:
        """An Arrow array over a contiguous copy of ``values`` (``pa.array`` would import
        pandas, a hundred megabytes for nothing)."""
        import pyarrow as pa

        dtype = np.int64 if kind == pa.int64() else np.float64
        data = np.ascontiguousarray(values, dtype=dtype)
        return pa.Array.from_buffers(kind, len(data), [None, pa.py_buffer(data)])

    def flush(self, rows: int) -> None:
        """Write the first ``rows`` rows of the block as the next part file."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        if rows <= 0:
            return
        data = self.block[:rows]
        arrays = [self._column(data[:, i], f.type) for i, f in enumerate(self.schema)]
        table = pa.Table.from_arrays(arrays, schema=self.schema)
        final = self.folder / f"part-{self.parts:06d}.parquet"
        hidden = self.folder / f".{final.name}.tmp"
        # dictionary encoding of float signals costs 4x the time and saves nothing
        pq.write_table(table, hidden, compression="snappy", use_dictionary=False)
        os.replace(hidden, final)
        self.parts += 1
        self.rows_written += rows


class NullRecorder:
    """A recorder that keeps nothing: the block the loop fills, and a flush that drops its
    rows (cosim.master.loop.run_metrics: the metrics are taken from the block first)."""

    def __init__(self, columns: dict[str, str], rows: int = 8192):
        self.columns = list(columns)
        self.block = np.zeros((rows, len(columns)))
        self.parts = 0
        self.rows_written = 0

    def flush(self, rows: int) -> None:
        """Count the first ``rows`` rows of the block as recorded; write nothing."""
        if rows > 0:
            self.rows_written += rows
