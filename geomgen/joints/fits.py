"""ISO 286 tolerance zones and fits, from the tables of ISO 286-2 (``tables.iso286``), and the
rings of a bearing (ISO 492 normal class).

A zone is written as ISO 286 does: a letter and a grade, ``H7`` for a hole, ``g6`` for a shaft.
Deviations are in micrometres; a fit's clearance is bore minus shaft, negative for interference.
"""

from __future__ import annotations

import re

from geomgen.joints import tables


def _parse(zone: str) -> tuple[str, int]:
    m = re.fullmatch(r"([A-Za-z]{1,2})(\d{1,2})", zone)
    if m is None:
        raise ValueError(f"tolerance zone {zone!r} is not a letter and a grade, such as H7 or g6")
    return m.group(1), int(m.group(2))


def deviations(zone: str, size_mm: float) -> tuple[float, float]:
    """(lower, upper) deviation of ``zone`` at ``size_mm`` from ISO 286-2, um.

    Raises:
        ValueError: a zone or size the tables held do not cover.
    """
    letter, grade = _parse(zone)
    i = tables.size_range(size_mm)
    t = tables.iso286()
    tabulated = t.get(("zone", zone))
    if tabulated is not None:
        upper, lower = (float(v) for v in tabulated[i].split("/"))
        return lower, upper
    it_row = t.get(("it", f"IT{grade}"))
    if it_row is None:
        raise ValueError(f"grade IT{grade} of {zone!r} is not in the ISO 286 table held")
    it = float(it_row[i])
    if letter.islower():
        if letter == "js":
            return -it / 2.0, it / 2.0
        if ("shaft_es", letter) in t:
            es = float(t[("shaft_es", letter)][i])
            return es - it, es
        if ("shaft_ei", letter) in t:
            ei = float(t[("shaft_ei", letter)][i])
            return ei, ei + it
    elif ("hole_EI", letter) in t:
        ei = float(t[("hole_EI", letter)][i])
        return ei, ei + it
    raise ValueError(f"tolerance zone {zone!r} is not in the ISO 286 table held")


def fit_clearance(bore_zone: str, shaft_zone: str, size_mm: float) -> tuple[float, float]:
    """(min, max) clearance of the fit bore_zone/shaft_zone at ``size_mm``, um (negative: interference)."""
    b_lo, b_hi = deviations(bore_zone, size_mm)
    s_lo, s_hi = deviations(shaft_zone, size_mm)
    return b_lo - s_hi, b_hi - s_lo


def ring_deviations(ring: str, size_mm: float) -> tuple[float, float]:
    """(lower, upper) deviation of a bearing's mean bore (``"inner"``) or outside diameter
    (``"outer"``) at ``size_mm``, ISO 492 normal class, um.

    Raises:
        ValueError: a size the table does not hold.
    """
    for r, lo, hi, upper, lower in tables.iso492():
        if r == ring and lo < size_mm <= hi:
            return lower, upper
    raise ValueError(f"no ISO 492 tolerance for a bearing's {ring} ring of {size_mm:g} mm in the table")


def bearing_clearance(seat: str, zone: str, size_mm: float) -> tuple[float, float]:
    """(min, max) clearance of a bearing ring on its seat, um: ``seat`` ``"shaft"`` (the inner
    ring's bore on a shaft of ``zone``) or ``"housing"`` (a housing bore of ``zone`` on the
    outer ring)."""
    if seat == "shaft":
        r_lo, r_hi = ring_deviations("inner", size_mm)
        s_lo, s_hi = deviations(zone, size_mm)
        return r_lo - s_hi, r_hi - s_lo
    r_lo, r_hi = ring_deviations("outer", size_mm)
    h_lo, h_hi = deviations(zone, size_mm)
    return h_lo - r_hi, h_hi - r_lo


RUNNING_BORES = ("H7", "G7", "F8", "E9", "D10", "C11")
"""Bore zones of running and sliding fits, tightest first, that a clearance in millimetres is matched to."""


def nearest_clearance_fit(clearance_mm: float, size_mm: float, *, shaft_zone: str = "h9") -> str:
    """``BORE/shaft``: the bore zone of ``RUNNING_BORES`` on ``shaft_zone`` whose clearance range
    holds ``clearance_mm`` nearest its middle; if none holds it, the one whose range is nearest.
    Fits with interference are never chosen.

    Raises:
        ValueError: no bore zone gives a clearance fit on that shaft zone.
    """
    best, key = "", (float("inf"), float("inf"))
    c = clearance_mm * 1000.0
    for bore in RUNNING_BORES:
        lo, hi = fit_clearance(bore, shaft_zone, size_mm)
        if lo < 0:
            continue
        k = (max(lo - c, c - hi, 0.0), abs(c - (lo + hi) / 2.0))
        if k < key:
            best, key = f"{bore}/{shaft_zone}", k
    if not best:
        raise ValueError(f"no clearance fit on a {shaft_zone} shaft among {RUNNING_BORES}")
    return best
