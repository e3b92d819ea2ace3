"""The sweep's report: the ``interference`` block of report.json and the clearance curves."""

from __future__ import annotations

import math

import numpy as np

from geomgen.interference.narrow import Queries
from geomgen.interference.result import PairResult
from geomgen.interference.grid import FINE_DEG
from geomgen.interference.tolerance import certified_floor, refine_statement, statement

FLOOR_EPS_MM = 1e-9
"""Rounding allowed when a certificate is compared with the floor the guarantee sets."""


def tolerance_statement() -> str:
    """The certified tolerance in words (report.json and report.md)."""
    return statement()


def pair_entry(r: PairResult) -> dict:
    """The report.json entry of one pair."""
    d = {"a": r.a, "b": r.b, "kind": r.kind,
         "min_clearance_mm": r.min_clearance_mm, "phase_deg": r.phase_deg,
         "collides": r.collides}
    if r.certified_min_mm is not None:
        d["certified_min_clearance_mm"] = r.certified_min_mm
    if r.window_deg is not None:
        d["window_deg"] = [float(r.window_deg[0]), float(r.window_deg[1])]
    if r.period_deg:
        d["period_deg"] = float(r.period_deg)
    if r.collides:
        d["contained"] = r.contained
        d["colliding_phases_deg"] = [list(c) for c in r.colliding_ranges_deg]
        d["penetration_volume_mm3"] = r.penetration_volume_mm3
    return d


def short_certificates(results: list[PairResult]) -> list[dict]:
    """The clear pairs whose certified minimum lies more than the tolerance below their
    measured clearance: {a, b, min_clearance_mm, certified_min_clearance_mm, floor_mm}
    each, in the pairs' order (the floor is the lowest certificate the guarantee allows)."""
    out = []
    for r in results:
        if r.collides or r.certified_min_mm is None:
            continue
        floor = certified_floor(r.min_clearance_mm)
        if r.certified_min_mm < floor - FLOOR_EPS_MM:
            out.append({"a": r.a, "b": r.b, "min_clearance_mm": r.min_clearance_mm,
                        "certified_min_clearance_mm": r.certified_min_mm, "floor_mm": floor})
    return out


def short_warnings(short: list[dict]) -> list[str]:
    """One warning per pair whose certificate falls short of the tolerance (report and CLI)."""
    return [f"the sweep could not certify {s['a']} x {s['b']} to {tolerance_statement()}: measured "
            f"{s['min_clearance_mm']:.4f} mm, certified only {s['certified_min_clearance_mm']:.4f} mm "
            f"(the guarantee needs {s['floor_mm']:.4f} mm); it may come that close" for s in short]


def summary(results: list[PairResult], phases_deg: np.ndarray) -> dict:
    """The ``interference`` block of report.json.  ``stats.all_clear_pairs_certified`` is
    true only when every clear pair's certificate lies within the tolerance of its
    measured clearance; the pairs whose certificate does not are in
    ``stats.uncertified_pairs`` (``short_certificates``)."""
    step = float(np.min(np.diff(phases_deg))) if len(phases_deg) > 1 else 0.0
    total = Queries()
    for r in results:
        total.add(r.queries)
    certified = [r.certified_min_mm for r in results if r.certified_min_mm is not None]
    short = short_certificates(results)
    guarantee = (f"Guarantee: no pair reported clear comes closer at any phase of the cycle (or of its "
                 f"window) than its certified minimum, which lies at most {tolerance_statement()} below "
                 f"its reported clearance, and every collision is reported, its ends located to "
                 f"{FINE_DEG:g} deg.")
    if short:
        names = ", ".join(f"{s['a']} x {s['b']}" for s in short)
        guarantee += (f" Not kept for {len(short)} pair{'s' if len(short) > 1 else ''}: {names}. Their "
                      f"certified minimum lies further below the measured clearance than that: they are "
                      f"certified only to the figure in the table.")
    return {
        "collides": any(r.collides for r in results),
        "min_clearance_mm": min((r.min_clearance_mm for r in results), default=math.inf),
        "step_deg": step,
        "phases": int(len(phases_deg)),
        "pairs": [pair_entry(r) for r in results],
        "stats": {"queries": total.as_dict(),
                  "phases_evaluated": int(sum(r.phases_evaluated for r in results)),
                  "certified_tolerance": tolerance_statement(),
                  "refined_to": refine_statement(),
                  "fine_step_deg": FINE_DEG,
                  "certified_min_clearance_mm": min(certified, default=math.inf),
                  "all_clear_pairs_certified": not short,
                  "uncertified_pairs": short,
                  "guarantee": guarantee},
    }


def _family(name: str) -> str:
    """A part name without its side and number: ``right/planet_gear_2`` -> ``planet_gear``."""
    return name.rsplit("/", 1)[-1].rstrip("0123456789").rstrip("_")


def clearance_curves(results: list[PairResult], *, count: int = 8
                     ) -> dict[tuple[str, str], tuple[np.ndarray, np.ndarray]]:
    """Measured clearance against phase for the closest pair of each of the ``count``
    closest kinds of pair (for the report's plots): the sweep's own checks, dense where
    the parts are close, no new queries.

    Returns:
        {(a, b): (phases (m,) deg, clearances (m,) mm)}; a colliding phase has clearance 0.
    """
    ranked: list[PairResult] = []
    kinds: set[tuple[str, ...]] = set()
    for r in sorted((r for r in results if r.kind != "joint" and r.samples is not None),
                    key=lambda r: r.min_clearance_mm):
        kind = tuple(_family(n) for n in (r.a, r.b))      # one curve per kind of pair
        if kind not in kinds and len(ranked) < count:
            kinds.add(kind)
            ranked.append(r)
    return {(r.a, r.b): r.samples for r in ranked if r.samples is not None}
