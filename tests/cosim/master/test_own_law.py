"""A law of a user's own, added as docs/laws.md says (a parameters type, a LawSpec and
register_law, no C twin), runs in the master's per-step loop on its numba kernel through the
compiled numba cycle (cosim/master/cycle.py): with Controller I's kernel under another name
it gives the run robocosim's C path gives Controller I, to the bit."""

from __future__ import annotations

import dataclasses

import numpy as np
import pyarrow.parquet as pq

from controller import laws
from controller.laws import catalog, gains
from controller.laws.kernels import controller1, register_law
from cosim import api
from cosim.master import loop, native_loop

MyLaw = gains.parameters_type("MyLaw", catalog.GAINS_C1, __name__,
                              "Controller I's gains, for a law of a user's own.")
register_law(MyLaw, controller1.kernel)


def test_a_users_law_runs_on_the_compiled_numba_cycle_and_equals_the_c_run(tmp_path):
    overrides = {"duration": 1.0, "error_window": [0.5, 1.0]}
    reference = api.load_scenario("controller1", overrides)
    spec = dataclasses.replace(laws.get("controller1"), name="my_law", title="My law",
                               params_type=MyLaw)
    mine = dataclasses.replace(reference, law=spec, params=MyLaw(*reference.params))
    assert native_loop.cycle_function(mine, None) is None       # no C kernels: numba
    ours = loop.run(mine, tmp_path / "mine", progress=False)
    theirs = loop.run(reference, tmp_path / "c", progress=False)
    assert ours.status == theirs.status == "ok"
    a, b = pq.read_table(ours.folder / "timeseries"), pq.read_table(theirs.folder /
                                                                    "timeseries")
    assert a.column_names == b.column_names and a.num_rows == b.num_rows == 201
    for name in a.column_names:
        x, y = a[name].to_numpy(), b[name].to_numpy()
        assert np.array_equal(x.view(np.uint64) if x.dtype == float else x,
                              y.view(np.uint64) if y.dtype == float else y), name
