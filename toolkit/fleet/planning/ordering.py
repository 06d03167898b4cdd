"""The passage order of a plan chosen for a short makespan (:mod:`toolkit.fleet.planning.planned`).

The rules decide every zone on the desired references alone; a robot that loses several
simultaneous arrivals can then finish long after the others. This search flips, one at a time,
the decisions that no rule forces (a robot starting or ending inside a zone, explicit priorities,
conflicts held for good are never touched) and keeps a flip when it shortens the planned makespan,
evaluated by the plan's own clock table (:func:`toolkit.fleet.planning.clock.planned_clock_rates`) on a
coarser time grid. A flip that would close a cycle in the event precedence graph is never tried, so
every order the search visits keeps the plan's deadlock argument; the plan it returns is then timed
at the run's sample time and certified (or not) by the analysis like any other: the search only
chooses among safe orders, it proves nothing.

Local search (first improvement): first the robot that finishes last goes first through every zone
where it waits, then single flips, its zones first. It is bounded by a number of evaluations, not by
time, so it is deterministic: same fleet, same order, on any machine.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

__all__ = ["OrderSearch", "improve_order"]


@dataclass(frozen=True)
class OrderSearch:
    """What the order search did.

    Attributes
    ----------
    evaluations : int
        Clock tables evaluated.
    flips : int
        Decisions reversed (kept).
    makespan_rules, makespan : float
        Planned makespan [s] of the rules' order and of the order returned, on the search's time grid
        (``inf`` when some robot never finishes).
    """

    evaluations: int = 0
    flips: int = 0
    makespan_rules: float = float("nan")
    makespan: float = float("nan")


def _score(finish):
    done = np.isfinite(finish)
    # Robots that never finish (held for good, stopped) are the same in every order: score the others.
    return (float(np.max(finish[done])) if done.any() else 0.0, float(np.sum(finish[done])), int((~done).sum()))


def _better(a, b, tol=1e-9):
    """Lexicographic: fewer robots that never finish, then a shorter makespan, then a smaller sum of finishes."""
    if a[2] != b[2]:
        return a[2] < b[2]
    if a[0] < b[0] - tol:
        return True
    return abs(a[0] - b[0]) <= tol and a[1] < b[1] - tol


def improve_order(decisions, flippable, evaluate, acyclic, max_evals: int = 8, bound: float = -np.inf):
    """Reverse single decisions while the planned makespan shrinks.

    Parameters
    ----------
    decisions : tuple of ZoneDecision
        The rules' decisions.
    flippable : sequence of bool
        Per decision: may it be reversed (no rule forces it)?
    evaluate : callable
        ``evaluate(decisions) -> finish`` (n,) planned finish times [s] (NaN or inf: never).
    acyclic : callable
        ``acyclic(decisions) -> bool``: does the event precedence graph stay acyclic?
    max_evals : int
        Most clock tables to evaluate (the rules' own included).
    bound : float
        A makespan no order can beat [s] (the uncoordinated one): the search stops once it is reached.

    Returns
    -------
    decisions : tuple of ZoneDecision
    report : OrderSearch
    """
    cand = [q for q, ok in enumerate(flippable) if ok]
    best = tuple(decisions)
    finish = np.asarray(evaluate(best), dtype=float)
    finish = np.where(np.isnan(finish), np.inf, finish)
    score, evals, flips = _score(finish), 1, 0
    first = score
    improved = bool(cand)
    while improved and evals < max_evals and score[0] > bound:
        improved = False
        last = int(np.argmax(np.where(np.isfinite(finish), finish, -np.inf)))
        # Moves: first the robot that finishes last goes first through every zone where it waits (one move),
        # then single zones, those where it waits first.
        mine = tuple(q for q in cand if best[q].lo == last)
        moves = ([mine] if len(mine) > 1 else []) + [(q,) for q in sorted(cand, key=lambda q: (best[q].lo != last, q))]
        for move in moves:
            if evals >= max_evals:
                break
            trial = list(best)
            for q in move:
                d = best[q]
                trial[q] = replace(d, hi=d.lo, lo=d.hi, rule=d.rule + "; reversed for a shorter makespan")
            trial = tuple(trial)
            if not acyclic(trial):
                continue
            f = np.asarray(evaluate(trial), dtype=float)
            f = np.where(np.isnan(f), np.inf, f)
            evals += 1
            s = _score(f)
            if _better(s, score):
                best, score, finish, flips, improved = trial, s, f, flips + 1, True
                break
    return best, OrderSearch(evals, flips, first[0], score[0])
