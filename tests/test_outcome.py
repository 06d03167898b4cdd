"""`outcome` has one meaning (toolkit.fleet.outcome): one word in metrics.json, --json, runs.csv, runs.parquet."""

import csv
import io
import json

import pytest

from toolkit.cli import main
from toolkit.fleet.outcome import Outcome, run_outcome


def test_a_collision_is_the_outcome_whatever_the_run_did_afterwards():
    assert run_outcome(1, "completed") is Outcome.COLLISION
    assert run_outcome(2, "aborted") is Outcome.COLLISION
    assert run_outcome(0, "completed") is Outcome.NO_COLLISION
    assert run_outcome(0, "deadlock") is Outcome.NO_COLLISION
    assert run_outcome(0, "aborted") is Outcome.ABORTED
    assert [o.value for o in Outcome] == ["collision", "no collision", "aborted", "refused"]


def test_a_collided_run_says_collision_in_metrics_json_the_json_document_runs_csv_and_parquet(tmp_path, capsys):
    # paper-exp1 (no coordination): robots 1 and 2 collide at 26.8 s; at 40 s the run is incomplete, not "completed"
    assert main(["simulate", "paper-exp1", "-o", str(tmp_path / "sim"), "--duration", "40", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    metrics = json.loads((tmp_path / "sim" / "metrics.json").read_text())
    assert metrics["collisions"] and metrics["status"] == "incomplete"
    assert doc["outcome"] == metrics["outcome"] == "collision"
    jsonschema = pytest.importorskip("jsonschema")
    from importlib import resources

    jsonschema.validate(doc, json.loads((resources.files("toolkit") / "schemas" / "simulate.json").read_text()))

    (tmp_path / "c.yaml").write_text(
        "name: c\nscenario: paper-exp1\nvary: {duration: [40]}\nseeds: 1\n"
        "metrics: [collisions, completed, outcome, run_status]\n"
    )
    fmt = ["--format", "parquet"] if _parquet() else []
    assert main(["campaign", str(tmp_path / "c.yaml"), "-o", str(tmp_path / "camp"), "--workers", "0", *fmt]) in (0, 1)
    (row,) = csv.DictReader(io.StringIO((tmp_path / "camp" / "runs.csv").read_text()))
    assert row["outcome"] == metrics["outcome"] and row["run_status"] == metrics["status"]
    assert int(row["collisions"]) == len(metrics["collisions"])
    if fmt:
        import pyarrow.parquet as pq

        (prow,) = pq.read_table(tmp_path / "camp" / "runs.parquet").to_pylist()
        assert prow["outcome"] == "collision" and prow["run_status"] == "incomplete"


def _parquet() -> bool:
    try:
        import pyarrow.parquet  # noqa: F401
    except ImportError:
        return False
    return True
