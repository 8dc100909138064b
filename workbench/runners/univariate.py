"""NBODY's univariate search, one routine for level 1 and level 2.

Level 1 uses it to reduce the error tau while tau > tau* (l. 880-884); level 2 uses it to
extremize the criterion Gamma over Z: "It operates on one variable at a time in the same
fashion as the univariate search scheme (in fact, the same subroutine is utilized for both
schemes)" (l. 1143). :func:`univariate_cycle` is that subroutine, for one cycle over the
variables; the callers decide when cycles stop (the 15N rule and tau* for level 1,
eq. (134) for level 2).
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np


def univariate_cycle(trial: Callable, best, steps: np.ndarray, better: Callable[[object, object], bool],
                     point: Callable = lambda e: e.x, may_try: Callable[[], bool] = lambda: True,
                     done: Callable[[object], bool] = lambda b: False,
                     skipped: Callable[[], None] = lambda: None, cap: np.ndarray | None = None):
    """One cycle of the univariate search over every variable in turn.

    For variable j the increment ``steps[j]`` is tried; while the candidate is ``better``
    the increment doubles and the search goes on from it; if the very first try is worse
    the direction is reversed once; the first worse candidate after an improvement ends the
    variable. ``steps[j]`` is left at half the last increment tried (the next cycle's start).

    ``trial(x, best)`` evaluates the point x (the current ``best`` with x_j moved) and
    returns a candidate, or None for a failed trial. A trial may move less far than asked
    (level 2 cuts a change of Z back while the level-1 error exceeds 0.3, l. 1153); the
    increment then doubles from the distance actually moved. ``point(candidate)`` is its
    vector of variables. ``may_try()`` false stops trying (a trajectory budget);
    ``done(best)`` true after an improvement ends the cycle at once. ``skipped()`` is
    called for each variable whose increment has vanished against it (x + s == x): a
    search step that tries nothing, where the caller honours a stop request and counts
    steps (Level1Problem.check), since no trajectory flies to do it.

    ``cap`` (per variable) bounds the increments: an increment that would double past it
    stays at it (the search then walks in steps of ``cap``), so an improving direction can
    never carry a variable off to 1e14 in a few dozen doublings.

    Returns (best, ended_by_done).
    """
    for j in range(len(steps)):
        s = steps[j]
        if s == 0.0 or point(best)[j] + s == point(best)[j]:
            skipped()
            continue  # the increment has vanished: nothing to try for this variable
        turned = False
        while may_try():
            base = point(best)
            x = base.copy()
            x[j] += s
            cand = trial(x, best)
            if cand is not None and better(cand, best):
                moved = point(cand)
                s = 2.0 * s if np.array_equal(moved, x) else 2.0 * (moved[j] - base[j])
                if cap is not None and abs(s) > cap[j]:
                    s = math.copysign(cap[j], s)
                best = cand
                turned = True
                if done(best):
                    return best, True
                continue
            if not turned:
                s = -s  # worse at once: try the other way
                turned = True
                continue
            break  # worse after an improvement: next variable
        steps[j] = s / 2.0
    return best, False
