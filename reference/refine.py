"""Refine a grid reference until it is accurate at the requested output times.

A grid reference must never be the reason a physically valid run is refused: instead of a
validity window (first output time, length, material), the reference solves on a ladder of
discretisations, each twice as fine in space and in time as the one before, and stops when two
successive levels agree to the tolerance.  For a scheme of order p in both space and time,

    u_l - u_exact ~ C 2^(-p l)   =>   |u_l - u_(l-1)| = (2^p - 1) |u_l - u_exact|,

so with p = 2 (Crank-Nicolson with a Rannacher start, P2 elements / cell-centred finite volumes)
the difference of the last two levels is three times the error of the finer one: reporting that
difference as the error estimate of the returned (finer) solution is conservative by a factor of
about 3 (Richardson 1911; Roache 1998, *Verification and Validation in Computational Science and
Engineering*, ch. 5: the grid-convergence estimate).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

#: Levels tried before giving up (level l is 2^l finer than level 0 in space and time).
MAX_LEVELS = 5


@dataclass(frozen=True)
class Refined:
    """A converged reference: ``values`` from the finest level solved, ``error_estimate`` =
    max |values - previous level| (same units), ``level`` the finest level, ``converged``
    whether the estimate met the tolerance within MAX_LEVELS."""

    values: np.ndarray
    error_estimate: float
    level: int
    converged: bool


def points_and_times(points, times, length: float, axis: str = "x", length_name: str = "length"):
    """The points (in [0, length]) and output times (non-negative, non-decreasing) a 1D grid
    reference is asked for, as float arrays; ValueError naming the argument otherwise."""
    points = np.atleast_1d(np.asarray(points, dtype=float))
    times = np.atleast_1d(np.asarray(times, dtype=float))
    if np.any(times < 0) or np.any(np.diff(times) < 0):
        raise ValueError("times must be non-negative and non-decreasing")
    if np.any(points < 0) or np.any(points > length):
        raise ValueError(f"{axis} must lie within [0, {length_name}]")
    return points, times


def refine_until(solve: Callable[[int], np.ndarray], tol: float, max_levels: int = MAX_LEVELS,
                 first_level: int = 0) -> Refined:
    """Solve at levels first_level, first_level + 1, ... until two successive levels agree to
    ``tol`` (max abs difference) or ``max_levels`` levels have been solved; ``solve(level)``
    returns the solution at that level on the caller's points.  A reference that does not
    converge is still returned (``converged`` False, its honest estimate attached): the caller
    reports it, it never refuses a run because of it."""
    if tol <= 0:
        raise ValueError("refine_until: tol must be positive")
    previous = solve(first_level)
    level = first_level
    estimate = float("inf")
    for level in range(first_level + 1, first_level + max_levels):
        current = solve(level)
        estimate = float(np.max(np.abs(current - previous))) if current.size else 0.0
        previous = current
        if estimate <= tol:
            break
    return Refined(previous, estimate, level, estimate <= tol)
