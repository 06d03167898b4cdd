"""The CLI's staging of output files (toolkit.cli.staging): a Ctrl-C during a figure is a Ctrl-C, after the figure.

matplotlib's renderer calls back into Python from C; a KeyboardInterrupt raised inside one of its converters comes
out as ``ValueError: Invalid bounding box`` (an internal error, exit 3, for a user's Ctrl-C: seen once in the
dozen-interrupts test of a campaign). The renderer now runs with SIGINT deferred: it finishes, then the interrupt is
raised as itself, and the figure is closed either way.
"""

import os
import signal

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402
from matplotlib.artist import Artist  # noqa: E402

from toolkit.cli.staging import Staging, deferred_sigint  # noqa: E402


class _Interrupting(Artist):
    """An artist that sends this process SIGINT while it is drawn, then records that drawing went on."""

    def __init__(self, log):
        super().__init__()
        self.log = log

    def draw(self, renderer):
        os.kill(os.getpid(), signal.SIGINT)
        self.log.append("drawn on")  # reached only if the interrupt is deferred


def test_a_ctrl_c_during_a_figure_is_raised_after_it_as_keyboardinterrupt_and_the_figure_is_closed(tmp_path):
    log = []
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    ax.add_artist(_Interrupting(log))
    stage = Staging()
    with pytest.raises(KeyboardInterrupt):
        stage.add_figure(tmp_path / "f.png", fig)
    assert log == ["drawn on"] and not plt.fignum_exists(fig.number) and not stage.files


def test_deferred_sigint_raises_once_after_the_block_and_restores_the_handler():
    before = signal.getsignal(signal.SIGINT)
    steps = []
    with pytest.raises(KeyboardInterrupt):
        with deferred_sigint():
            os.kill(os.getpid(), signal.SIGINT)
            steps.append("after the signal")
            os.kill(os.getpid(), signal.SIGINT)
            steps.append("after the second")
    assert steps == ["after the signal", "after the second"] and signal.getsignal(signal.SIGINT) is before
    with deferred_sigint():  # no signal: nothing raised
        steps.append("quiet")
    assert steps[-1] == "quiet"


def test_a_ctrl_c_during_an_animation_stops_it_between_frames(monkeypatch):
    """The animation renders frame after frame for seconds: a Ctrl-C is not deferred to its end but raised at the
    next frame, in Python (toolkit.cli.fleet._animation_bytes), never inside the renderer."""
    from types import SimpleNamespace

    from toolkit.cli import fleet
    from toolkit.report import animation

    frames = []

    def fake_write(res, paths, diameter, file, title, progress):
        for k in range(5):
            os.kill(os.getpid(), signal.SIGINT)  # arrives while frame k "renders"
            frames.append(k)  # the frame is finished: the renderer is never cut
            progress(1)

    monkeypatch.setattr(animation, "frame_indices", lambda res: range(5))
    monkeypatch.setattr(animation, "write_animation", fake_write)
    before = signal.getsignal(signal.SIGINT)
    sc = SimpleNamespace(robots=[], diameter=0.07, name="x")
    with pytest.raises(KeyboardInterrupt):
        fleet._animation_bytes(None, sc)
    assert frames == [0] and signal.getsignal(signal.SIGINT) is before
