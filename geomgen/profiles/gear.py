"""Involute spur gear profiles, cut by a basic rack with a tip fillet.

The tooth flank is the analytic involute of the base circle; the root is the
trochoid that the rack's tip fillet cuts, so the fillet meets the flank
tangentially, and teeth too few to avoid undercut come out undercut as a rack
would cut them.  The outline is sampled to a chordal tolerance; tip and root
circles are true arcs.

Frame: gear centre at the origin, tooth 0 centred on the +x axis, angles in rad.
"""

from __future__ import annotations

import math
from typing import Any
from dataclasses import dataclass

import numpy as np

from geomgen.memo import memo
from geomgen.profiles.contour import Contour, rotate_points
from geomgen.profiles.sampling import sample_curve


@dataclass(frozen=True)
class GearSpec:
    """One spur gear.

    Attributes:
        m: module, mm.
        z: tooth count.
        alpha: pressure angle, rad.
        x: profile-shift coefficient.
        ha: addendum coefficient ha*.
        hf: dedendum coefficient hf*.
        rho_f: rack tip fillet radius coefficient (radius rho_f * m).
        thinning: tooth thickness removed on the reference pitch circle, mm
            (half of the mesh's circumferential backlash).
    """

    m: float
    z: int
    alpha: float = math.radians(20.0)
    x: float = 0.0
    ha: float = 1.0
    hf: float = 1.25
    rho_f: float = 0.38
    thinning: float = 0.0


def gear_specs(rack: Any, teeth: list[tuple[int, float]]) -> tuple[GearSpec, ...]:
    """The gears of one train cut by one basic rack, each thinned by half the mesh backlash.

    Args:
        rack: the train's rack settings (``m``, ``alpha`` deg, ``ha``, ``hf``, ``rho_f``,
            ``backlash`` mm), as in ``geomgen.params.gears.RackSettings``.
        teeth: (tooth count, profile-shift coefficient) of each gear.
    """
    return tuple(GearSpec(m=rack.m, z=z, alpha=math.radians(rack.alpha), x=x, ha=rack.ha, hf=rack.hf,
                          rho_f=rack.rho_f, thinning=rack.backlash / 2.0) for z, x in teeth)


@dataclass(frozen=True)
class GearRadii:
    """Radii of a gear, mm: reference pitch r, base rb, tip ra, root rf."""

    r: float
    rb: float
    ra: float
    rf: float


def inv(a: float | np.ndarray) -> float | np.ndarray:
    """Involute function tan(a) - a."""
    return np.tan(a) - a


def radii(g: GearSpec) -> GearRadii:
    """Pitch, base, tip and root radii of ``g`` (mm), from the rack coefficients and shift."""
    r = g.m * g.z / 2.0
    return GearRadii(r=r, rb=r * math.cos(g.alpha), ra=r + g.m * (g.ha + g.x),
                     rf=r - g.m * (g.hf - g.x))


def pitch_half_angle(g: GearSpec) -> float:
    """Half the tooth thickness at the reference pitch circle, as an angle (rad)."""
    s = g.m * (math.pi / 2.0 + 2.0 * g.x * math.tan(g.alpha)) - g.thinning
    return s / (2.0 * radii(g).r)


def base_half_angle(g: GearSpec) -> float:
    """Polar angle (rad) where the upper flank's involute leaves the base circle."""
    return pitch_half_angle(g) + float(inv(g.alpha))


def flank_half_angle(g: GearSpec, radius: float | np.ndarray) -> float | np.ndarray:
    """Polar angle (rad) of the upper involute flank at ``radius`` (mm, >= rb)."""
    rb = radii(g).rb
    a = np.arccos(np.clip(rb / np.asarray(radius, dtype=float), -1.0, 1.0))
    return base_half_angle(g) - inv(a)


def involute_points(g: GearSpec, t: np.ndarray) -> np.ndarray:
    """Upper-flank involute points (n, 2), mm, at roll angles ``t`` (rad, >= 0)."""
    rb = radii(g).rb
    gam = base_half_angle(g) - t
    return rb * np.column_stack([np.cos(gam) - t * np.sin(gam), np.sin(gam) + t * np.cos(gam)])


def min_teeth_without_undercut(g: GearSpec) -> float:
    """Smallest tooth count a basic rack cuts without undercut: 2 (ha* - x) / sin^2(alpha)."""
    return 2.0 * (g.ha - g.x) / math.sin(g.alpha) ** 2


def rack_undercuts(g: GearSpec) -> bool:
    """True when the rack's straight flank reaches past the interference point (undercut).

    The straight flank ends where the tip fillet meets it, (r - yc) / sin(alpha) + rho
    from the pitch point along the line of action; the line of action touches the
    base circle r sin(alpha) from the pitch point.
    """
    k = _rack(g)
    return (k.r - k.yc) / math.sin(g.alpha) + k.rho > k.r * math.sin(g.alpha) + 1e-12


@dataclass(frozen=True)
class _Rack:
    """The generating rack, in the frame where the gear space is centred on +y."""

    r: float        # rolling (reference pitch) radius
    yc: float       # fillet centre height above the gear centre
    uc: float       # fillet centre offset from the rack tooth centre line
    rho: float      # fillet radius
    phi0: float     # gear turn where the fillet touches the root circle
    phi_t: float    # gear turn where the fillet hands over to the straight flank


def _rack(g: GearSpec) -> _Rack:
    rd = radii(g)
    rho = g.rho_f * g.m
    s = 2.0 * pitch_half_angle(g) * rd.r
    w = (math.pi * g.m - s) / 2.0            # rack tooth half width on the rolling line
    yc = rd.rf + rho
    uc = w - (rd.r - yc) * math.tan(g.alpha) - rho / math.cos(g.alpha)
    if uc < -1e-12:
        raise ValueError(f"rack tip fillet radius {rho:.3f} mm does not fit the rack tooth tip")
    uc = max(uc, 0.0)
    phi0 = -uc / rd.r
    phi_t = ((rd.r - yc) / math.tan(g.alpha) - uc) / rd.r
    return _Rack(rd.r, yc, uc, rho, phi0, phi_t)


def _fillet_points(k: _Rack, phi: np.ndarray) -> np.ndarray:
    """Points the rack tip fillet cuts, at gear turns ``phi``, in the space-on-+y frame."""
    cx = k.uc + k.r * phi
    cy = np.full_like(phi, k.yc)
    # the cut point lies on the line through the pitch point I = (0, r), beyond the centre
    dx, dy = cx - 0.0, cy - k.r
    n = np.hypot(dx, dy)
    px = cx + k.rho * dx / n
    py = cy + k.rho * dy / n
    c, s = np.cos(phi), np.sin(phi)
    return np.column_stack([c * px - s * py, s * px + c * py])


def _segment_intersection(a: np.ndarray, b: np.ndarray) -> tuple[int, int, np.ndarray] | None:
    """First crossing of polylines a (n, 2) and b (m, 2): (segment of a, segment of b, point)."""
    p, r = a[:-1], a[1:] - a[:-1]
    q, s = b[:-1], b[1:] - b[:-1]
    for i in range(len(p)):
        rxs = r[i, 0] * s[:, 1] - r[i, 1] * s[:, 0]
        qp = q - p[i]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (qp[:, 0] * s[:, 1] - qp[:, 1] * s[:, 0]) / rxs
            u = (qp[:, 0] * r[i, 1] - qp[:, 1] * r[i, 0]) / rxs
        hit = np.nonzero((np.abs(rxs) > 1e-15) & (t > 1e-12) & (t <= 1.0) & (u >= 0.0) & (u <= 1.0))[0]
        if len(hit):
            j = int(hit[0])
            return i, j, p[i] + t[j] * r[i]
    return None


@dataclass(frozen=True)
class HalfTooth:
    """The upper half of tooth 0, root to tip, in the gear frame.

    Attributes:
        fillet: (n, 2) root fillet points from the root circle up to the flank, mm.
        flank: (m, 2) involute points from the fillet up to the tip circle, mm.
        flank_t: (m,) roll angles of the involute points, rad.
        undercut: True when the fillet trochoid cuts into the involute.
    """

    fillet: np.ndarray
    flank: np.ndarray
    flank_t: np.ndarray
    undercut: bool


def half_tooth(g: GearSpec, tol: float = 0.01) -> HalfTooth:
    """Sample the upper half of tooth 0 to chordal tolerance ``tol`` (mm).

    Raises:
        ValueError: the tooth is pointed, or the fillet does not fit.
    """
    rd = radii(g)
    if rd.rf <= 0:
        raise ValueError("root circle radius is not positive: too few teeth for the dedendum")
    if flank_half_angle(g, rd.ra) <= 0:
        raise ValueError("teeth are pointed: the flanks meet below the tip circle")
    k = _rack(g)
    to_gear = math.pi / g.z - math.pi / 2.0          # space-on-+y frame -> gear frame

    def fillet_curve(phi: np.ndarray) -> np.ndarray:
        return rotate_points(_fillet_points(k, np.asarray(phi, dtype=float)), to_gear)

    def flank_curve(t: np.ndarray) -> np.ndarray:
        return involute_points(g, np.asarray(t, dtype=float))

    t_tip = math.sqrt((rd.ra / rd.rb) ** 2 - 1.0)
    phi = sample_curve(fillet_curve, k.phi0, k.phi_t, tol) if k.phi_t > k.phi0 else np.array([k.phi0])
    fil = fillet_curve(phi)
    undercut = rack_undercuts(g)
    # where undercut, the fillet trochoid cuts into the involute: keep each up to their crossing
    hit = (_segment_intersection(fil, flank_curve(sample_curve(flank_curve, 0.0, t_tip, tol)))
           if undercut else None)
    if hit is None:
        # the fillet hands over to the straight rack flank on the involute (or the undercut
        # is shallower than the sampling can show): join there, tangentially
        r_join = float(np.hypot(*fil[-1]))
    else:
        i, _, pt = hit
        fil = fil[: i + 2]
        r_join = float(np.hypot(*pt))
    t = sample_curve(flank_curve, math.sqrt(max((r_join / rd.rb) ** 2 - 1.0, 0.0)), t_tip, tol)
    inv_pts = flank_curve(t)
    fil[-1] = inv_pts[0]
    return HalfTooth(fillet=fil, flank=inv_pts, flank_t=t, undercut=undercut)


def _mirror(xy: np.ndarray) -> np.ndarray:
    return xy * np.array([1.0, -1.0])


@memo(maxsize=64)
def gear_outline(g: GearSpec, tol: float = 0.01) -> tuple[Contour, HalfTooth]:
    """The whole gear outline as a counter-clockwise contour with true tip and root arcs (kept
    for the next call with an equal gear, ``geomgen.memo``: a nudge elsewhere leaves it alone).

    Args:
        g: the gear.
        tol: chordal tolerance of the sampled flanks and fillets, mm.

    Returns:
        The contour and the half tooth it is patterned from.
    """
    ht = half_tooth(g, tol)
    upper = np.vstack([ht.fillet, ht.flank[1:]])          # root -> tip, angles decreasing
    lower = _mirror(upper)                                 # root -> tip, angles increasing
    rd = radii(g)
    a_tip = 2.0 * math.atan2(upper[-1, 1], upper[-1, 0])   # tip arc sweep
    a_root_up = math.atan2(upper[0, 1], upper[0, 0])
    root_sweep = 2.0 * math.pi / g.z - 2.0 * a_root_up      # to the next tooth's lower root
    tooth = np.vstack([lower, upper[::-1]])
    bulge = np.zeros(len(tooth))
    bulge[len(lower) - 1] = math.tan(a_tip / 4.0)
    has_root_arc = root_sweep * rd.rf > 1e-9
    if has_root_arc:
        bulge[-1] = math.tan(root_sweep / 4.0)
    else:
        tooth, bulge = tooth[:-1], bulge[:-1]
    pitch = 2.0 * math.pi / g.z
    xy = np.vstack([rotate_points(tooth, i * pitch) for i in range(g.z)])
    return Contour(xy, np.tile(bulge, g.z)), ht
