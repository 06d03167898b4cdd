"""Columnar and typed outputs: runs.parquet holds the rows of runs.csv, and a run is a python-control response."""

import csv
import io
import json
import os
import subprocess
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ENV = {**os.environ, "PYTHONPATH": ROOT, "MPLBACKEND": "Agg"}

CAMPAIGN = """name: tiny
scenario: paper-exp2
vary:
  coordination.gamma: [0.1, 0.15]
  duration: [20]
seeds: 2
seed: 3
perturb: {initial_pose: [0.01, 0.01, 5.0]}
metrics: [collisions, min_distance, completed, makespan, max_abs_omega, theorem1, outcome]
"""


@pytest.mark.slow
def test_runs_parquet_has_the_rows_of_runs_csv_with_types_and_units(tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    (tmp_path / "tiny.yaml").write_text(CAMPAIGN)
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "toolkit",
            "campaign",
            "tiny.yaml",
            "-o",
            "out",
            "--workers",
            "0",
            "--format",
            "parquet",
        ],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        env=ENV,
    )
    assert r.returncode in (0, 1), r.stderr
    rows = list(csv.DictReader(io.StringIO((tmp_path / "out" / "runs.csv").read_text())))
    table = pq.read_table(tmp_path / "out" / "runs.parquet")
    assert table.column_names == list(rows[0]) and table.num_rows == len(rows) == 4
    got = table.to_pylist()
    for want, have in zip(rows, got):
        for c, text in want.items():
            v = have[c]
            if isinstance(v, float):
                assert (np.isnan(v) and text in ("", "nan")) or v == float(text), (c, text, v)
            else:
                assert ("" if v is None else str(v)) == text, (c, text, v)
    assert table.schema.field("min_distance").type == "double" and table.schema.field("run").type == "int64"
    units = json.loads(table.schema.metadata[b"cftc.units"])
    assert units["min_distance"] == "m" and units["makespan"] == "s" and units["max_abs_omega"] == "rad/s"
    assert units["coordination.gamma"] == "m"
    assert table.schema.field("makespan").metadata[b"unit"] == b"s"


def test_a_run_as_timeresponsedata_replays_with_the_exact_zoh():
    control = pytest.importorskip("control")
    import toolkit
    from toolkit.model.unicycle import zoh_step

    res = toolkit.simulate(toolkit.load_scenario("paper-exp1").setup(duration=8.0))
    tr = res.to_timeresponse()
    assert isinstance(tr, control.TimeResponseData)
    n, K = res.n, len(res.v)
    assert tr.states.shape == (3 * n, K) and tr.inputs.shape == (2 * n, K) and tr.time.shape == (K,)
    assert tr.state_labels[:3] == [f"x[{res.names[0]}]", f"y[{res.names[0]}]", f"theta[{res.names[0]}]"]
    T = float(tr.time[1] - tr.time[0])
    for r in range(n):  # the states follow from the inputs held over each sample: x_{k+1} = zoh(x_k, u_k, T)
        x, y, th = (tr.states[3 * r + i].copy() for i in range(3))
        nx, ny, nth = zoh_step(x[:-1], y[:-1], th[:-1], tr.inputs[2 * r, :-1], tr.inputs[2 * r + 1, :-1], T)
        assert np.max(np.hypot(nx - x[1:], ny - y[1:])) < 1e-12
