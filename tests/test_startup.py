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
    monkeypatch.setattr(app, "_dispatch", _plain_bug)
    assert app.main(["derive"]) == 3
    assert "internal error: TypeError: a bug of ours" in capsys.readouterr().err
