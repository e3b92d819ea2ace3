"""Newton-Euler for every moving body, solved for the load in every link at each frame.

Each part's required wrench is m (a - g) at its centre and Izz alpha about it (planar motion:
every turn is about z, gravity is -y).  Parts joined by fixed joints move as one body; the
links between bodies (``links.Link``) carry what the bodies' wrenches, less the applied loads
(the spring, the soil, a carried block, friction), require.  At each frame the three
equations of each body are solved for the links' unknowns by least squares: a mechanism
whose links are statically determinate gives the exact solution (the residual is reported);
one with redundant links (two carriers sharing the manifolds) gets the least-norm sharing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from geomgen.joints.model import FRAME
from geomgen.loads.links import Link
from geomgen.loads.mass import MassProps
from geomgen.loads.motion import Kinematics

GRAVITY = np.array([0.0, -9.81])
"""Gravity in the machine frame (y up), m/s^2."""


@dataclass(frozen=True)
class Load:
    """A known load on a part: ``force`` (n, 2) N at ``point`` (n, 2) m, machine frame, and a
    ``moment`` (n,) N m; ``external`` loads (the soil, a carried block) are left out when ideal."""

    label: str
    part: str
    force: np.ndarray
    point: np.ndarray
    moment: np.ndarray | None = None
    external: bool = False


def cross(p: np.ndarray, f: np.ndarray) -> np.ndarray:
    """(n,) z of p x f for (n, 2) arrays."""
    return p[:, 0] * f[:, 1] - p[:, 1] * f[:, 0]


def body_of(parts: list[str], joints: tuple) -> dict[str, str]:
    """part -> its body's name: the parts joined by fixed joints share one (the frame's is
    ``FRAME``), named by the first of them in ``parts``' order."""
    root = {p: p for p in [FRAME, *parts]}

    def find(p: str) -> str:
        while root[p] != p:
            root[p] = root[root[p]]
            p = root[p]
        return p

    order = {p: i for i, p in enumerate([FRAME, *parts])}
    for j in joints:
        a, b = j.parts
        if j.kind == "fixed" and a in root and b in root:
            ra, rb = find(a), find(b)
            if ra != rb:
                keep, drop = (ra, rb) if order[ra] < order[rb] else (rb, ra)
                root[drop] = keep
    return {p: find(p) for p in parts}


def required(kin: Kinematics, props: dict[str, MassProps]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """part -> (force (n, 2) N, moment about the origin (n,) N m) its motion requires:
    m (a_c - g) and Izz alpha + c x m (a_c - g)."""
    out = {}
    for names, c, acc in _centres(kin, props):
        for k, name in enumerate(names):
            mp = props[name]
            f = mp.mass_kg * (acc[:, k] - GRAVITY)
            out[name] = (f, mp.izz_kg_m2 * kin.angle(name)[2] + cross(c[:, k], f))
    return {name: out[name] for name in props}


def _centres(kin: Kinematics, props: dict[str, MassProps]) -> list[tuple[list[str], np.ndarray, np.ndarray]]:
    """The parts' centres grouped by the pose they ride on: (names, positions (n, k, 2) m,
    accelerations (n, k, 2) m/s^2), as ``kin.point`` gives them one by one."""
    groups: dict[int, list[str]] = {}
    for name in props:
        groups.setdefault(id(kin.stacked(name)), []).append(name)
    out = []
    for names in groups.values():
        cos, sin, tx, ty = (v[:, :, None] for v in kin.stacked(names[0]))       # (3, n, 1)
        x = np.array([props[p].centre_mm[0] for p in names], dtype=float)
        y = np.array([props[p].centre_mm[1] for p in names], dtype=float)
        xs = np.stack([cos * x - sin * y + tx, sin * x + cos * y + ty], axis=-1) * 1e-3     # (3, n, k, 2)
        out.append((names, xs[1], (xs[2] - 2 * xs[1] + xs[0]) / kin.h ** 2))
    return out


@dataclass(frozen=True)
class Solution:
    """Each link's wrench on its part ``b``, (n, 3) (fx, fy N, mz N m about its point), in the
    links' order, and the equations' worst residual over the frames, relative to the largest
    required load."""

    wrench: list[np.ndarray]
    residual: float


@dataclass(frozen=True)
class System:
    """The bodies' equations at every frame, A x = rhs, before the known loads: what the three
    solves of one analysis (ideal, with the meshes' radial forces, with friction) share.

    Attributes:
        A: (n, r, u) the links' unknowns in each body's three equations.
        row: body -> its first equation's row.
        need: (n, r) what the bodies' motion requires.
        inverse: (n, u, r) A's inverse where A is square and regular at every frame, else its
            pseudo-inverse (the least-norm least-squares solution).
    """

    A: np.ndarray
    row: dict[str, int]
    need: np.ndarray
    inverse: np.ndarray


def system(links: list[Link], body: dict[str, str], need: dict[str, tuple[np.ndarray, np.ndarray]]) -> System:
    """The equations of ``solve`` with no known load, factored once."""
    bodies = sorted({body[p] for p in need if body[p] != FRAME} |
                    {body[x] for ln in links for x in (ln.a, ln.b) if x != FRAME and body.get(x, FRAME) != FRAME})
    row = {b: 3 * i for i, b in enumerate(bodies)}
    n = len(next(iter(need.values()))[0])
    cols = sum(ln.basis.shape[1] for ln in links)
    A = np.zeros((n, 3 * len(bodies), cols))
    rhs = np.zeros((n, 3 * len(bodies)))
    col = 0
    for ln in links:
        for holder, sign in ((ln.b, 1.0), (ln.a, -1.0)):
            bx = FRAME if holder == FRAME else body[holder]
            if bx == FRAME:
                continue
            r, e = row[bx], ln.basis
            k = e.shape[1]
            A[:, r, col:col + k] += sign * e[:, :, 0]
            A[:, r + 1, col:col + k] += sign * e[:, :, 1]
            A[:, r + 2, col:col + k] += sign * (e[:, :, 2] + ln.point[:, 0:1] * e[:, :, 1]
                                                - ln.point[:, 1:2] * e[:, :, 0])
        col += ln.basis.shape[1]
    for part, (f, m) in need.items():
        if body[part] != FRAME:
            r = row[body[part]]
            rhs[:, r:r + 2] += f
            rhs[:, r + 2] += m
    return System(A, row, rhs, _inverse(A))


def solve(links: list[Link], body: dict[str, str], need: dict[str, tuple[np.ndarray, np.ndarray]],
          loads: list[Load], *, equations: System | None = None) -> Solution:
    """The links' wrenches at every frame that balance each body (see the module); ``equations``:
    ``system(links, body, need)`` when the caller holds it.

    Raises:
        ValueError: a link names a part with no body.
    """
    eq = system(links, body, need) if equations is None else equations
    rhs = eq.need.copy()
    for ld in loads:
        if body[ld.part] != FRAME:
            r = eq.row[body[ld.part]]
            rhs[:, r:r + 2] -= ld.force
            rhs[:, r + 2] -= cross(ld.point, ld.force) + (0.0 if ld.moment is None else ld.moment)
    x = np.einsum("nij,nj->ni", eq.inverse, rhs)
    scale = max(float(np.abs(rhs).max()), 1e-12)
    residual = float(np.abs(np.einsum("nij,nj->ni", eq.A, x) - rhs).max()) / scale
    out, col = [], 0
    for ln in links:
        k = ln.basis.shape[1]
        out.append(np.einsum("nk,nkj->nj", x[:, col:col + k], ln.basis))
        col += k
    return Solution(out, residual)


def _inverse(A: np.ndarray) -> np.ndarray:
    """(n, u, r): the inverse of each A (n, r, u) where A is square and regular (a determinate
    mechanism), else the batched pseudo-inverse: x = inverse rhs solves |A x - rhs| least.
    The last one is kept for an equal A (a nudge that moves masses, not links)."""
    held = _LAST[0] if _LAST else None                  # read once: another thread may replace it
    if held is not None and held[0].shape == A.shape and np.array_equal(held[0], A):
        return held[1]
    inv = None
    if A.shape[1] == A.shape[2]:
        try:
            inv = np.linalg.inv(A)
        except np.linalg.LinAlgError:
            pass
    if inv is None:
        inv = np.linalg.pinv(A)
    inv.flags.writeable = False
    _LAST[:] = [(A.copy(), inv)]
    return inv


_LAST: list[tuple[np.ndarray, np.ndarray]] = []
"""The last (A, its inverse)."""
