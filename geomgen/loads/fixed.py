"""What a fixed joint carries: the load of the parts it holds on, where cutting it frees them.

Parts held by fixed joints are one body in the balance.  Where a fixed joint is the only
path between two groups of a body's parts (a bridge of its fixed joints), cutting it frees
the group that does not hold the frame (else the smaller): the joint carries what that
group's motion requires less what the other links and loads put on it.  A fixed joint on a
loop of fixed joints (a strap welded to a funnel and screwed to the plate the funnel is on)
shares its load with the loop, which the rigid balance cannot split: it gets none.  Nor does
a joint that holds only fasteners or a bearing's ring on their part (a set of screws, spacers,
a bearing): they carry the load of the joint they fasten, which has its own row.
"""

from __future__ import annotations

import numpy as np

from geomgen.joints.model import FRAME
from geomgen.loads.analysis import LoadResult
from geomgen.loads.solver import cross


def _wrench_on(res: LoadResult, side: set[str]) -> tuple[np.ndarray, np.ndarray]:
    """(force (n, 2) N, moment about the origin (n,) N m) the fixed joint must put on ``side``."""
    n = len(res.kin.phases_deg)
    f, m = np.zeros((n, 2)), np.zeros(n)
    for part in sorted(side):                   # a set: summed in a fixed order
        if part in res.need:
            f, m = f + res.need[part][0], m + res.need[part][1]
    for ld in res.loads:
        if ld.part in side:
            f = f - ld.force
            m = m - cross(ld.point, ld.force) - (0.0 if ld.moment is None else ld.moment)
    for ln, w in zip(res.model.links, res.wrench):
        for part, sign in ((ln.b, 1.0), (ln.a, -1.0)):
            if part in side:
                f = f - sign * w[:, :2]
                m = m - sign * (w[:, 2] + cross(ln.point, w[:, :2]))
    return f, m


HARDWARE = frozenset({"screw", "spacer", "bearing", "bush"})
"""Kinds of parts that ride on the joint they fasten."""


def _side(edges: dict[str, list[tuple[int, str]]], skip: int, root: str) -> set[str]:
    """Every part the fixed joints (``edges``: part -> [(joint index, other part)]) join to
    ``root`` without joint ``skip``."""
    seen, todo = {root}, [root]
    while todo:
        for k, q in edges.get(todo.pop(), ()):
            if k != skip and q not in seen:
                seen.add(q)
                todo.append(q)
    return seen


def fixed_peaks(res: LoadResult, joints, kinds: dict[str, str]) -> dict[str, tuple[float, float, float]]:
    """fixed joint name -> (its peak force N, the phase deg where it occurs, its peak moment
    N m about its first seat's centre, else the held part's origin), for each fixed joint that is a bridge of its body's
    fixed joints between parts the loads know, and holds more than hardware (``kinds``:
    part -> kind)."""
    known = set(res.body) | {FRAME}
    fixed = [j for j in joints if j.kind == "fixed" and set(j.parts) <= known]
    edges: dict[str, list[tuple[int, str]]] = {}
    for i, j in enumerate(fixed):
        a, b = j.parts
        edges.setdefault(a, []).append((i, b))
        edges.setdefault(b, []).append((i, a))
    out = {}
    for i, j in enumerate(fixed):
        a, b = j.parts
        side = _side(edges, i, a)
        if b in side:                           # on a loop of fixed joints
            continue
        if FRAME in side:
            side = _side(edges, i, b)
        if not side or all(kinds.get(q) in HARDWARE for q in side):
            continue
        held = a if a in side else b
        f, m = _wrench_on(res, side)
        at = (j.seats[0].part, j.seats[0].centre) if j.seats else (held, (0.0, 0.0))
        origin = res.kin.position(*at)
        m_at = m - cross(origin, f)
        mag = np.linalg.norm(f, axis=1)
        k = int(np.argmax(mag))
        out[j.joint] = (float(mag[k]), float(res.kin.phases_deg[k]), float(np.abs(m_at).max()))
    return out
