"""Which candidates are best: Pareto fronts over the objectives, feasible designs only.  Pure."""

from __future__ import annotations

from typing import Any

import numpy as np

from geomgen.explore.study import Study


def dominated(points: np.ndarray) -> np.ndarray:
    """For (n, k) points to minimise, a boolean (n,) mask: True where another point is at least
    as good in every objective and better in one."""
    p = np.asarray(points, dtype=float)
    if len(p) == 0:
        return np.zeros(0, dtype=bool)
    le = np.all(p[None, :, :] <= p[:, None, :], axis=2)      # [i, j]: j at least as good as i
    lt = np.any(p[None, :, :] < p[:, None, :], axis=2)
    return np.any(le & lt, axis=1)


def fronts(points: np.ndarray) -> list[np.ndarray]:
    """Indices of the successive non-dominated fronts of (n, k) points to minimise."""
    left = np.arange(len(points))
    out = []
    while len(left):
        mask = ~dominated(points[left])
        out.append(left[mask])
        left = left[~mask]
    return out


def signed(study: Study, row: dict[str, Any]) -> list[float] | None:
    """A row's objectives as values to minimise (``max`` objectives negated), or None if missing."""
    values = row["objectives"]
    if any(v is None for v in values):
        return None
    return [float(v) if o.sense == "min" else -float(v) for o, v in zip(study.objectives, values)]


def best_rows(study: Study, rows: dict[int, dict[str, Any]]) -> list[dict[str, Any]]:
    """Up to ``study.best`` feasible candidates (not the base): whole Pareto fronts in turn,
    each sorted by its objectives and id, the last one thinned evenly; without objectives, the
    largest clearances first."""
    feasible = [r for i, r in sorted(rows.items()) if i > 0 and r["feasible"]]
    if not study.objectives:
        return sorted(feasible, key=lambda r: (-(r["min_clearance_mm"] or 0.0), r["id"]))[:study.best]
    scored = [(r, signed(study, r)) for r in feasible]
    scored = [(r, s) for r, s in scored if s is not None]
    if not scored:
        return []
    points = np.array([s for _, s in scored])
    chosen: list[dict[str, Any]] = []
    for front in fronts(points):
        members = sorted(front.tolist(), key=lambda i: (tuple(points[i]), scored[i][0]["id"]))
        room = study.best - len(chosen)
        if len(members) > room:
            picks = np.unique(np.round(np.linspace(0, len(members) - 1, room)).astype(int))
            members = [members[i] for i in picks]
        chosen += [scored[i][0] for i in members]
        if len(chosen) >= study.best:
            break
    return chosen


def front_rows(study: Study, rows: dict[int, dict[str, Any]]) -> list[dict[str, Any]]:
    """The feasible candidates on the first Pareto front, sorted by their objectives."""
    scored = [(r, signed(study, r)) for i, r in sorted(rows.items()) if i > 0 and r["feasible"]]
    scored = [(r, s) for r, s in scored if s is not None]
    if not scored:
        return []
    points = np.array([s for _, s in scored])
    first = fronts(points)[0]
    return [scored[i][0] for i in sorted(first.tolist(), key=lambda i: (tuple(points[i]), scored[i][0]["id"]))]


def closest_rows(rows: dict[int, dict[str, Any]], n: int) -> list[dict[str, Any]]:
    """The ``n`` infeasible candidates that miss their constraints by least (errors last)."""
    miss = [r for i, r in sorted(rows.items()) if i > 0 and not r["feasible"]]
    return sorted(miss, key=lambda r: (r["violation"], r["id"]))[:n]
