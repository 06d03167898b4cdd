"""The entry point's Ctrl-C (toolkit.startup): an interrupt is exit 130 even when a C extension renames it.

matplotlib's pybind11 converters report a ``KeyboardInterrupt`` raised inside them as another error
(``TypeError: affine_transform(): incompatible function arguments``, seen once in a fresh-clone CI run's
dozen-interrupts test of a campaign building its figures). The handler the entry point installs counts the
interrupts it raised, and the entry point asks that count before it calls an error internal.
"""

import os
import signal

import pytest

from toolkit.cli import app
from toolkit.startup import interrupt_raised, sigint_outside_imports


def _renamed_interrupt(args):
    """A command whose C extension turns the Ctrl-C it gets into a TypeError, as matplotlib's converters do."""
    try:
        os.kill(os.getpid(), signal.SIGINT)
    except KeyboardInterrupt:
        raise TypeError("affine_transform(): incompatible function arguments") from None
    raise AssertionError("the SIGINT did not interrupt")


def _solver_stopped(args):
    """A C solver that checks the signals, gets the Ctrl-C and reports its stop as an infeasible problem."""
    from toolkit.errors import ParameterError

    try:
        os.kill(os.getpid(), signal.SIGINT)
    except KeyboardInterrupt:
        raise ParameterError("limits: infeasible (the solver stopped: User_Requested_Stop)") from None
    raise AssertionError("the SIGINT did not interrupt")


def _plain_bug(args):
    raise TypeError("a bug of ours")


def test_the_handler_counts_the_interrupts_it_raised_and_a_new_block_starts_from_none():
    with sigint_outside_imports():
        assert not interrupt_raised()
        with pytest.raises(KeyboardInterrupt):
            os.kill(os.getpid(), signal.SIGINT)
        assert interrupt_raised()
    with sigint_outside_imports():
        assert not interrupt_raised()


def test_an_interrupt_renamed_by_a_c_extension_exits_130_and_a_bug_without_one_exits_3(monkeypatch, capsys):
    monkeypatch.setattr(app, "_dispatch", _renamed_interrupt)
    assert app.main(["derive"]) == 130
    err = capsys.readouterr().err
    assert err.startswith("cftc: interrupted") and "internal error" not in err
    monkeypatch.setattr(app, "_dispatch", _solver_stopped)  # bad input after a Ctrl-C: still the Ctrl-C
    assert app.main(["derive"]) == 130 and capsys.readouterr().err.startswith("cftc: interrupted")
    monkeypatch.setattr(app, "_dispatch", _plain_bug)
    assert app.main(["derive"]) == 3
    assert "internal error: TypeError: a bug of ours" in capsys.readouterr().err


class _RenamingSensor:
    """A user's sensor stage backed by a C extension that renames the Ctrl-C it gets (at sample ``at``)."""

    def __init__(self, at):
        self.at = at

    def start(self, n, pose0):
        return None

    def measure(self, memory, k, x, y, theta):
        if k == self.at:
            _renamed_interrupt(None)
        return memory, (x, y, theta)


def test_a_renamed_interrupt_in_a_loop_stage_aborts_the_run_as_an_interrupt_not_as_an_error():
    from toolkit.fleet import simulate
    from toolkit.fleet.loop import Status
    from toolkit.scenarios.schema import load_scenario

    setup = load_scenario("paper-exp2").setup(sensor=_RenamingSensor(50), duration=4.0)
    with sigint_outside_imports():
        res = simulate(setup)
    assert res.status is Status.ABORTED and "interrupted at t = 2.00 s (KeyboardInterrupt)" in res.reason
    res = simulate(setup)  # the same TypeError outside cftc's block (no handler counting): a failing stage
    assert res.status is Status.ABORTED and res.reason.startswith("TypeError in the loop at t = 2.00 s")


def test_a_renamed_interrupt_in_a_campaign_run_is_never_an_error_row(monkeypatch):
    import toolkit.campaign.execution as ex

    monkeypatch.setattr(ex, "_run_one", lambda spec, r: _renamed_interrupt(None))
    run = type("R", (), {"index": 0, "combination": 0, "replicate": 0, "seed": 1, "fleet_seed": 1, "values": ()})()
    spec = type("S", (), {"vary": (), "metrics": ("collisions",)})()
    with sigint_outside_imports(), pytest.raises(KeyboardInterrupt):
        ex._row(spec, run, {})
    monkeypatch.setattr(ex, "columns", lambda spec: ["run", "status", "error"])
    row = ex._row(spec, run, {})  # outside the block: the run's error is recorded in its row
    assert row["status"] == "error" and "TypeError" in row["error"]
