"""Pairs in the same relative motion, up to a phase shift, share one verdict.

The distance of two parts at a phase depends only on their two meshes and on the pose of
one in the other's frame.  When pair B's relative pose at every phase equals pair A's a
fixed phase shift later (the four manifolds of the seed meter, each a quarter turn behind
the last; arm 2 of the planter half a turn behind arm 1), B's distance curve is A's
shifted: so are its minimum, its collisions and its certificate.  Swapped pairs (B's
second part is A's first) compare the inverse relative pose.  A pair matches only when
its meshes are byte-identical to the other's: a part made longer never shares.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass, replace

import numpy as np

from geomgen.interference.narrow import Queries
from geomgen.interference.result import PairResult
from geomgen.mechanisms.assembly import Poses
from geomgen.parts.solid import Part

POSE_TOL = 1e-6
"""Largest difference (mm, and mm of turn at the parts' radius) between two relative
motions that still count as the same; the certificate is lowered by the difference."""


def mesh_key(part: Part) -> bytes:
    """A digest of a part's mesh (vertices and faces): equal only for identical meshes."""
    h = hashlib.sha256(np.ascontiguousarray(part.vertices, dtype=float).tobytes())
    h.update(np.ascontiguousarray(part.faces, dtype=np.int64).tobytes())
    return h.digest()


def relative_motion(pa: Poses, pb: Poses) -> np.ndarray:
    """(n, 5) pose of part a in part b's frame at each phase: offset x, y, z (mm), and the
    cosine and sine of a's turn against b."""
    (ca, sa), (cb, sb) = pa.cos_sin, pb.cos_sin
    d = pa.translate - pb.translate
    return np.column_stack([cb * d[:, 0] + sb * d[:, 1], cb * d[:, 1] - sb * d[:, 0], d[:, 2],
                            ca * cb + sa * sb, sa * cb - ca * sb])


@dataclass(frozen=True)
class Shift:
    """Pair B's motion is pair A's ``nodes`` fine nodes later (``deg`` later), its parts
    swapped if ``swapped``; the two motions differ by at most ``error_mm``."""

    nodes: int
    deg: float
    swapped: bool
    error_mm: float


def find_shift(rel_a: np.ndarray, rel_b: np.ndarray, *, radius: float) -> tuple[int, float] | None:
    """The cyclic shift s (fine nodes) with rel_b[i] = rel_a[(i + s) % m] for every i, and
    the largest difference (mm), or None.

    Args:
        rel_a, rel_b: (m, 5) relative motions over one cycle of m fine nodes (the cycle's
            end left out), from ``relative_motion``.
        radius: the largest distance of a point of the moving part from its axis, mm: a
            difference of turn counts that much.
    """
    if rel_a.shape != rel_b.shape or len(rel_a) == 0:
        return None
    scale = np.array([1.0, 1.0, 1.0, radius, radius])
    near = np.max(np.abs(rel_a - rel_b[0]) * scale, axis=1) <= POSE_TOL
    best: tuple[int, float] | None = None
    for s in np.flatnonzero(near)[:16]:
        err = _difference(rel_a, rel_b, int(s), radius)
        if err <= POSE_TOL and (best is None or err < best[1]):
            best = (int(s), err)
    return best


def _difference(rel_a: np.ndarray, rel_b: np.ndarray, s: int, radius: float) -> float:
    """Largest difference (mm) between rel_b (m, 5) and rel_a s nodes on (cyclically): of
    the offset, plus of the turn at ``radius``."""
    diff = np.abs(np.roll(rel_a, -s, axis=0) - rel_b)
    return float(np.max(diff[:, :3])) + radius * float(np.max(diff[:, 3:]))


def _cycle_nodes(poses: dict[str, Poses], *, h: float, k: int, cycle: float) -> int | None:
    """Fine nodes in one cycle, when the cycle is a whole number of sampling steps (k fine
    steps of h deg) and the poses cover it; else None (nothing can be shifted round)."""
    m = int(round(cycle / h))
    n = min(len(p.rotate_z) for p in poses.values()) if poses else 0
    if m < 1 or m % k or abs(m * h - cycle) > 1e-9 * max(1.0, cycle) or n < m + 1:
        return None
    return m


class _Meshes:
    """Each mesh's digest and radius about its axis, computed once (parts that share a mesh
    share its vertex array)."""

    def __init__(self, parts: dict[str, Part]) -> None:
        self.parts = parts
        self._keys: dict[int, bytes] = {}

    def key(self, name: str) -> bytes:
        v = self.parts[name].vertices
        if id(v) not in self._keys:
            self._keys[id(v)] = mesh_key(self.parts[name])
        return self._keys[id(v)]

    def radius(self, name: str) -> float:
        """The largest distance (mm) of a vertex of part ``name`` from its z axis."""
        v = self.parts[name].vertices
        return float(np.max(np.hypot(v[:, 0], v[:, 1]))) if len(v) else 0.0


def wrap_phase(phase: float, start: float, cycle: float) -> float:
    """``phase`` brought into [start, start + cycle)."""
    out = start + (phase - start) % cycle
    return start if math.isclose(out, start + cycle, abs_tol=1e-9) else out


def shifted(r: PairResult, *, a: str, b: str, shift: Shift, start: float, cycle: float,
            point: tuple[float, float, float] | None) -> PairResult:
    """Pair (a, b)'s verdict from the verdict ``r`` of a pair whose motion is ``shift``
    ahead: every phase moved back by ``shift.deg`` into [start, start + cycle).

    Args:
        point: where the worst overlap lies in the machine for (a, b) (computed by the
            caller from the poses), for a colliding pair.
    """
    def back(p: float) -> float:
        return wrap_phase(p - shift.deg, start, cycle)

    runs: list[tuple[float, float]] = []
    end = start + cycle
    for lo, hi in r.colliding_ranges_deg:
        lo2, hi2 = lo - shift.deg, hi - shift.deg
        while hi2 < start:
            lo2, hi2 = lo2 + cycle, hi2 + cycle
        if lo2 >= start:
            runs.append((lo2, hi2) if hi2 < end else (lo2, end))
            if hi2 >= end:
                runs.append((start, hi2 - cycle))
        else:
            runs += [(start, hi2), (lo2 + cycle, end)]
    runs = _merged(sorted(runs))
    samples = None
    if r.samples is not None:
        ph, d = r.samples
        moved = start + np.mod(np.asarray(ph) - shift.deg - start, cycle)
        moved[np.isclose(moved, start + cycle, rtol=0.0, atol=1e-9)] = start
        order = np.argsort(moved, kind="stable")
        samples = (moved[order], d[order])
    certified = None if r.certified_min_mm is None else max(0.0, r.certified_min_mm - shift.error_mm)
    return replace(r, a=a, b=b, phase_deg=back(r.phase_deg), colliding_ranges_deg=runs,
                   certified_min_mm=certified, queries=Queries(), phases_evaluated=0,
                   point=point if r.collides else r.point, samples=samples)


def _merged(runs: list[tuple[float, float]]) -> list[tuple[float, float]]:
    out: list[tuple[float, float]] = []
    for lo, hi in runs:
        if out and lo <= out[-1][1] + 1e-9:
            out[-1] = (out[-1][0], max(out[-1][1], hi))
        else:
            out.append((lo, hi))
    return out


def plan_shares(pairs: list, parts: dict[str, Part], poses: dict[str, Poses], *, h: float, k: int,
                cycle: float) -> list[tuple[int, Shift] | None]:
    """For each pair, (index of an earlier pair whose verdict it takes, the shift), or None
    when it must be swept itself.

    Args:
        pairs: the assembly's ``PairSpec`` list.
        parts: the parts by name.  poses: each part's poses at the fine phases (the
            cycle's end included), h deg apart.
        h: the fine step, deg.  k: fine steps per sampling step: shifts are whole
            sampling steps, found on the sampling phases and confirmed on the fine ones.
        cycle: the assembly's cycle, deg.

    A pair checked over a window shares only with a pair over the same window, unshifted.
    Nothing is shared when the cycle is not a whole number of sampling steps, or the
    motion does not repeat after a cycle.
    """
    out: list[tuple[int, Shift] | None] = [None] * len(pairs)
    m = _cycle_nodes(poses, h=h, k=k, cycle=cycle)
    if m is None:
        return out
    meshes = _Meshes(parts)
    key, radius = meshes.key, meshes.radius
    coarse = {name: Poses(p.translate[: m + 1: k], p.rotate_z[: m + 1: k]) for name, p in poses.items()}
    rels: dict[tuple[str, str], tuple[np.ndarray, np.ndarray] | None] = {}

    def rel(a: str, b: str) -> tuple[np.ndarray, np.ndarray] | None:
        """The relative motion at the sampling phases of one cycle and its shift-invariant
        moments (means and mean squares of its columns), or None when it does not repeat."""
        if (a, b) not in rels:
            r = relative_motion(coarse[a], coarse[b])
            ok = np.allclose(r[-1], r[0], rtol=0.0, atol=POSE_TOL)
            rels[(a, b)] = (r[:-1], np.r_[r[:-1].mean(axis=0), (r[:-1] ** 2).mean(axis=0)]) if ok else None
        return rels[(a, b)]

    fine: dict[tuple[str, str], np.ndarray] = {}

    def fine_rel(a: str, b: str) -> np.ndarray:
        if (a, b) not in fine:
            fine[(a, b)] = relative_motion(poses[a], poses[b])[:m]
        return fine[(a, b)]

    def confirm(j: int, a: str, b: str, s: int) -> float | None:
        """The difference (mm) of pair j's fine motion s sampling steps on and (a, b)'s."""
        mine, theirs = relative_motion(poses[a], poses[b])[:m], fine_rel(pairs[j].a, pairs[j].b)
        err = _difference(theirs, mine, s * k, radius(a))
        return err if err <= POSE_TOL else None

    reps: dict[tuple, list[int]] = {}
    for i, pr in enumerate(pairs):
        head = (pr.kind, pr.period_deg, pr.window_deg)
        for swapped, (a, b) in ((False, (pr.a, pr.b)), (True, (pr.b, pr.a))):
            sig = (key(a), key(b), *head)
            mine = rel(a, b) if sig in reps else None
            if mine is None:
                continue
            for j in reps[sig]:
                theirs = rel(pairs[j].a, pairs[j].b)
                # a shift leaves the moments as they were: most pairs differ there already
                if theirs is None or not np.allclose(theirs[1], mine[1], rtol=0.0,
                                                     atol=POSE_TOL * max(1.0, radius(a)) * 4):
                    continue
                found = find_shift(theirs[0], mine[0], radius=radius(a))
                if found is None or (pr.window_deg is not None and found[0] != 0):
                    continue
                err = confirm(j, a, b, found[0])
                if err is not None:
                    out[i] = (j, Shift(found[0] * k, found[0] * k * h, swapped, err))
                    break
            if out[i] is not None:
                break
        if out[i] is None:
            reps.setdefault((key(pr.a), key(pr.b), *head), []).append(i)
    return out


def self_periods(pairs: list, parts: dict[str, Part], poses: dict[str, Poses], *, h: float, k: int,
                 cycle: float) -> dict[int, float]:
    """Pairs of two identical meshes whose distance repeats within the cycle, by index: the
    period (deg), a whole number of sampling steps.

    When part b's pose in a's frame at phase p equals a's pose in b's frame at phase
    p + s (arm 2 of the planter is arm 1 half a turn later), the distance at p + s is the
    distance at p, so one stretch of s degrees holds every verdict.  Pairs over a window,
    and pairs with a period already, are left as they are.
    """
    out: dict[int, float] = {}
    m = _cycle_nodes(poses, h=h, k=k, cycle=cycle)
    if m is None:
        return out
    meshes = _Meshes(parts)
    for i, pr in enumerate(pairs):
        if pr.window_deg is not None or pr.period_deg or len(parts[pr.a].vertices) != len(parts[pr.b].vertices):
            continue
        if meshes.key(pr.a) != meshes.key(pr.b):
            continue
        ab = Poses(poses[pr.a].translate[: m + 1: k], poses[pr.a].rotate_z[: m + 1: k])
        ba = Poses(poses[pr.b].translate[: m + 1: k], poses[pr.b].rotate_z[: m + 1: k])
        r_ab, r_ba = relative_motion(ab, ba), relative_motion(ba, ab)
        if not np.allclose(r_ab[-1], r_ab[0], rtol=0.0, atol=POSE_TOL):
            continue
        radius = meshes.radius(pr.a)
        found = find_shift(r_ab[:-1], r_ba[:-1], radius=radius)
        if found is None or found[0] == 0:
            continue
        fine_ab = relative_motion(poses[pr.a], poses[pr.b])[:m]
        fine_ba = relative_motion(poses[pr.b], poses[pr.a])[:m]
        if _difference(fine_ab, fine_ba, found[0] * k, radius) <= POSE_TOL:
            s = found[0] * k * h
            out[i] = min(s, cycle - s)       # d(p) = d(p + s) = d(p - s): both are periods
    return out
