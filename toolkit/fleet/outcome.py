"""What a run did, in one word: :class:`Outcome`, the ``outcome`` of metrics.json, runs.csv and ``--json``.

One meaning everywhere: ``collision`` when the discs of some pair overlapped (a distance to collision
(29) below 0) at least once, whatever the run did afterwards; ``no collision`` when the run went to its
end without one; ``aborted`` when it stopped early (Ctrl-C, an error) before any overlap, so that no
claim is made about the rest; ``refused`` when ``cftc simulate`` did not run it. How the run *ended*
(completed, incomplete, deadlock, collided with ``--stop-on-collision``, aborted) is its ``status``,
another word (in runs.csv the column ``run_status``).
"""

from __future__ import annotations

from enum import Enum

__all__ = ["Outcome", "run_outcome"]


class Outcome(str, Enum):
    """What a run did (the values are the words written)."""

    COLLISION = "collision"
    NO_COLLISION = "no collision"
    ABORTED = "aborted"
    REFUSED = "refused"

    def __str__(self) -> str:
        return self.value


def run_outcome(collisions: int, status: str) -> Outcome:
    """The outcome of a run that ran.

    Parameters
    ----------
    collisions : int
        Number of collisions recorded (pairs whose discs came to overlap).
    status : str
        How the run ended (:class:`toolkit.fleet.loop.state.Status` value: ``completed``, ``incomplete``,
        ``deadlock``, ``collided``, ``aborted``).

    Returns
    -------
    Outcome
        ``collision`` if any, else ``aborted`` for an aborted run, else ``no collision``.
    """
    if collisions:
        return Outcome.COLLISION
    return Outcome.ABORTED if str(status) == "aborted" else Outcome.NO_COLLISION
