"""One candidate, judged in process by the same steps as ``geomgen check``, writing nothing.

The order makes the cheap verdicts first: validate the parameters, build the mechanism and
its metrics, check the constraints that need no sweep, and only if they all hold, sweep.
A design that collides is never feasible (``check`` would exit 1 on it).  Every constraint
is checked again on the full report after the sweep: a mechanism's ``after_sweep`` may
complete a metric (the planter's goal 6), and only ever makes it stricter, so a cheap
constraint that fails before the sweep could not hold after it.
"""

from __future__ import annotations

import math
import time
import traceback
from typing import Any

import numpy as np
from pydantic import ValidationError

from geomgen.explore import keypaths
from geomgen.explore.study import Constraint, Study
from geomgen.params import ParamError, Params, schemas

STAGES = ("validation", "build", "constraints", "sweep", "time limit", "internal")
"""What settled a candidate: its parameters were refused, its build failed, a constraint known
before the sweep failed, the sweep ran, it ran out of time, or geomgen failed on it."""
ERROR_VIOLATION = 1e9
"""The constraint violation given to a candidate that could not be evaluated (for NSGA-II)."""


class TimeLimit(Exception):
    """The candidate ran past its time limit."""


def report_before_sweep(assembly: Any, params: Any) -> dict[str, Any]:
    """The report data of a built design that needs no sweep: parameters, derived, metrics, parts."""
    from geomgen.export.report import report_data
    return report_data(assembly, params.model_dump(mode="json"), "", [], interference={})


def evaluate(study: Study, cid: int, values: dict[str, Any]) -> dict[str, Any]:
    """Judge candidate ``cid``: the base parameters with ``values`` (key path -> value) set.
    Candidate 0, the base design, is swept even when a cheap constraint fails, for reference.

    Returns:
        The result row: ``id``, ``values``, ``columns`` (each constraint and objective key path
        -> its value, None when not reached), ``objectives`` (floats or None), ``feasible``,
        ``min_clearance_mm`` (None unless swept), ``violation`` (0 when feasible), ``stage``
        (one of ``STAGES``) and ``error`` (empty when none).  Never raises for a bad design.
    """
    row: dict[str, Any] = {"id": cid, "values": values, "columns": {}, "objectives": [None] * len(study.objectives),
                           "feasible": False, "min_clearance_mm": None, "violation": ERROR_VIOLATION,
                           "stage": "validation", "error": ""}
    deadline = time.monotonic() + study.time_limit_s

    def check_time(_: str = "") -> None:
        if time.monotonic() > deadline:
            raise TimeLimit(f"over the time limit of {study.time_limit_s:g} s")

    try:
        _judge(study, values, row, check_time, settle_early=cid != 0)
    except ParamError as exc:
        row["error"] = str(exc)
    except TimeLimit as exc:
        row["stage"], row["error"] = "time limit", str(exc)
    except Exception as exc:            # a bug in geomgen on this design: recorded, the study goes on
        row["stage"] = "internal"
        row["error"] = f"internal error: {type(exc).__name__}: {exc} | " + \
            traceback.format_exc().strip().splitlines()[-1]
    return row


def _judge(study: Study, values: dict[str, Any], row: dict[str, Any], check_time: Any, *,
           settle_early: bool) -> None:
    from geomgen.interference.report import summary
    from geomgen.interference.sweep import sweep
    from geomgen.mechanisms import registry
    from geomgen.pipeline import build
    schema = schemas()[study.mechanism]
    try:
        params: Params = schema.model_validate(keypaths.with_values(study.base, values))  # type: ignore[assignment]
    except ValidationError as exc:
        from geomgen.params.loader import _explain
        raise _explain(exc, schema, study.base, "candidate") from None
    row["stage"] = "build"
    assembly = build(params)
    check_time()
    data = report_before_sweep(assembly, params)
    row["stage"] = "constraints"
    cheap = [c for c in study.constraints if c.cheap]
    if _fill(study, data, row, cheap) > 0 and settle_early:
        return
    row["stage"] = "sweep"
    phases = np.arange(0.0, assembly.cycle_deg - 1e-9, float(params.output.sweep_step))
    results = sweep(assembly, phases, progress=check_time, workers=1)
    after = registry.get(assembly.mechanism).after_sweep
    if after is not None:
        assembly = after(assembly, results)
    data = report_before_sweep(assembly, params)
    data["interference"] = summary(results, phases)
    clearance = float(data["interference"]["min_clearance_mm"])
    row["min_clearance_mm"] = clearance if math.isfinite(clearance) else None
    violation = _fill(study, data, row, list(study.constraints))
    if data["interference"]["collides"]:
        violation += 1.0 + max(0.0, -clearance)
    row["violation"] = violation
    row["feasible"] = violation == 0.0


def _fill(study: Study, data: dict[str, Any], row: dict[str, Any], constraints: list[Constraint]) -> float:
    """Put the constraint and objective values of ``data`` in ``row``; returns the total violation."""
    total = 0.0
    for c in constraints:
        try:
            value, violation = measure(c, data)
        except KeyError:                # the base design has the key, this one does not
            value, violation = None, 1.0
            row["error"] = f"key '{c.key}' is not in this design's report.json"
        row["columns"][c.key] = value
        total += violation
    for i, o in enumerate(study.objectives):
        try:
            value = keypaths.get(data, o.key)
        except KeyError:
            continue                    # known after the sweep
        row["columns"][o.key] = row["objectives"][i] = float(value)
    row["violation"] = total
    return total


def measure(c: Constraint, data: dict[str, Any]) -> tuple[Any, float]:
    """A constraint's value in ``data`` and how far it is violated (0 when it holds).

    With ``*`` the value is the worst item: all true (or any true, when false is required),
    the smallest item against a ``min``, else the largest.

    Raises:
        KeyError: the key path names nothing in ``data``.
    """
    items = [v for _, v in keypaths.leaves(data, c.key)]
    if c.equals is not None:
        wrong = sum(1 for v in items if bool(v) != c.equals)
        value = all(bool(v) for v in items) if c.equals else any(bool(v) for v in items)
        return value, float(wrong)
    nums = [float(v) for v in items]
    low = min(nums)
    high = max(nums)
    violation = (max(0.0, c.lo - low) if c.lo is not None else 0.0) + \
                (max(0.0, high - c.hi) if c.hi is not None else 0.0)
    return (low if c.lo is not None else high), violation
