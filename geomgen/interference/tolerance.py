"""The sweep's promise in numbers: how close a clear pair's certified minimum lies to its
measured one, and how closely the minimum itself is measured.  One place, so that the
walks, the report and the tests state the same thing."""

from __future__ import annotations

import math

ABS_TOL_MM = 0.01
"""Absolute part of the certified tolerance, mm; also how closely a minimum is measured."""
REL_TOL = 0.02
"""Relative part of the certified tolerance."""
AIM = 0.9
"""The walks aim at this share of the tolerance, so that rounding never crosses it."""


def tolerance(clearance: float) -> float:
    """The certified tolerance (mm) of a clear pair: max(0.01 mm, 2 % of its clearance)."""
    return max(ABS_TOL_MM, REL_TOL * clearance) if math.isfinite(clearance) else 0.0


def certified_floor(clearance: float) -> float:
    """The lowest certified minimum (mm) the guarantee allows a clear pair whose smallest
    measured clearance is ``clearance``: that less ``tolerance``, never below 0."""
    if not math.isfinite(clearance):
        return 0.0
    return max(0.0, clearance - tolerance(clearance))


def certified_goal(clearance: float) -> float:
    """The bound (mm) the walks bring every phase interval up to, given the smallest
    clearance measured so far (``AIM`` of the tolerance below it)."""
    if not math.isfinite(clearance):
        return -math.inf
    return clearance - AIM * tolerance(clearance)


def refine_tolerance(clearance: float) -> float:
    """How closely (mm) the smallest clearance of a pair is searched for: ``AIM`` of the
    tolerance, never finer than ``ABS_TOL_MM`` (a pair 30 mm apart is certified to 0.6 mm, so
    its minimum is searched to 0.54 mm, not to 0.01 mm)."""
    if not math.isfinite(clearance):
        return 0.0
    return max(ABS_TOL_MM, AIM * REL_TOL * clearance)


def refine_goal(clearance: float) -> float:
    """Where the search for the smallest clearance may stop (mm): no interval's bound more
    than ``AIM`` of the tolerance below it."""
    if not math.isfinite(clearance):
        return -math.inf
    return clearance - AIM * tolerance(clearance)


def refine_statement() -> str:
    """How closely a clear pair's smallest clearance is searched for, in words."""
    return f"max({ABS_TOL_MM:g} mm, {100 * AIM * REL_TOL:g} % of the clearance)"


def statement() -> str:
    """The certified tolerance in words (report.json and report.md)."""
    return f"max({ABS_TOL_MM:g} mm, {100 * REL_TOL:g} % of the clearance)"
