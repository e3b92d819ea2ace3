"""Two spur gears in mesh: the centre distance that closes, contact ratio, and mesh phase."""

from __future__ import annotations

import math

from geomgen.memo import memo
from geomgen.params.errors import GeometryError
from geomgen.profiles.gear import GearSpec, inv, radii


def working_pressure_angle(alpha: float, z1: int, z2: int, x1: float, x2: float) -> float:
    """Working pressure angle (rad) of an external pair with profile shifts x1, x2.

    Solves inv(aw) = inv(alpha) + 2 tan(alpha) (x1 + x2) / (z1 + z2) by Newton's method.
    """
    target = float(inv(alpha)) + 2.0 * math.tan(alpha) * (x1 + x2) / (z1 + z2)
    if target <= 0:
        raise ValueError("profile shifts too negative: no working pressure angle")
    aw = alpha
    for _ in range(60):
        f = math.tan(aw) - aw - target
        aw -= f / (math.tan(aw) ** 2)
        aw = min(max(aw, 1e-6), math.pi / 2 - 1e-6)
        if abs(f) < 1e-15:
            break
    return aw


def working_centre_distance(g1: GearSpec, g2: GearSpec) -> float:
    """Centre distance (mm) at which the external pair meshes without backlash from shift."""
    aw = working_pressure_angle(g1.alpha, g1.z, g2.z, g1.x, g2.x)
    return g1.m * (g1.z + g2.z) / 2.0 * math.cos(g1.alpha) / math.cos(aw)


def check_centre_distance(g1: GearSpec, g2: GearSpec, a: float, *, key: str,
                          what: str, tol: float = 1e-6) -> float:
    """Raise unless the pair closes on the given centre distance ``a`` (mm).

    Args:
        g1, g2: the gears (same module and pressure angle).
        a: the centre distance the mechanism imposes, mm.
        key: the parameter key that sets ``a``, for the error message.
        what: the pair's name in the message, e.g. ``"sun Z1 = 39 and planet Z2 = 39"``.
        tol: allowed mismatch, mm.

    Returns:
        The working centre distance, mm.
    """
    if g1.m != g2.m or g1.alpha != g2.alpha:
        raise GeometryError("gears in mesh need the same module and pressure angle", key=key)
    aw = working_centre_distance(g1, g2)
    if abs(aw - a) > tol:
        raise GeometryError(
            f"centre distance {a:g} mm does not close for {what}, module {g1.m:g} and "
            f"shifts {g1.x:g}, {g2.x:g}: they mesh at {aw:.4f} mm",
            key=key, allowed=f"{aw:.4f} mm, or change the tooth counts, module or shifts")
    return aw


def contact_ratio(g1: GearSpec, g2: GearSpec) -> float:
    """Transverse contact ratio of the external pair at its working centre distance."""
    r1, r2 = radii(g1), radii(g2)
    aw = working_pressure_angle(g1.alpha, g1.z, g2.z, g1.x, g2.x)
    a = working_centre_distance(g1, g2)
    path = (math.sqrt(r1.ra ** 2 - r1.rb ** 2) + math.sqrt(r2.ra ** 2 - r2.rb ** 2)
            - a * math.sin(aw))
    return path / (math.pi * g1.m * math.cos(g1.alpha))


def mesh_rotation(z1: int, theta1: float, z2: int, psi: float) -> float:
    """Turn (rad) of gear 2, centred in direction ``psi`` from gear 1, that meshes with gear 1.

    Each gear's tooth 0 lies on its local +x axis.  Gear 1 is turned by ``theta1``.
    A tooth of gear 1 facing gear 2 meets a space of gear 2, and rolling keeps it so.
    """
    f1 = ((psi - theta1) * z1 / (2.0 * math.pi)) % 1.0
    return psi + math.pi - (2.0 * math.pi / z2) * (0.5 - f1)


def _gear_polygon(g: GearSpec, tol: float):
    import shapely

    from geomgen.profiles.contour import discretize
    from geomgen.profiles.gear import gear_outline

    return shapely.Polygon(discretize(gear_outline(g, tol)[0], tol))


def overlap_area(g1: GearSpec, g2: GearSpec, a: float, turn2: float, tol: float) -> float:
    """Overlap area (mm^2) of the sampled outlines: gear 1 at the origin, unturned; gear 2 at
    (a, 0) turned by ``turn2`` rad.  Zero when the teeth clear."""
    from shapely import affinity

    p2 = affinity.translate(affinity.rotate(_gear_polygon(g2, tol), turn2, origin=(0, 0),
                                            use_radians=True), a, 0.0)
    return _gear_polygon(g1, tol).intersection(p2).area


@memo(maxsize=32)
def measure_backlash(g1: GearSpec, g2: GearSpec, a: float, tol: float, *,
                     iterations: int = 40) -> float:
    """Circumferential backlash (mm, on gear 2's reference pitch circle) of the sampled outlines.

    Gear 1 is held; gear 2 is turned both ways from its mesh phase until its teeth touch
    (bisection on the overlap area).  This is the backlash of the cut part, chords included.

    Raises:
        ValueError: the gears overlap at the mesh phase.
    """
    import shapely
    from shapely import affinity

    p1 = _gear_polygon(g1, tol)
    base = _gear_polygon(g2, tol)

    def overlaps(turn: float) -> bool:
        p2 = affinity.translate(affinity.rotate(base, turn, origin=(0, 0), use_radians=True), a, 0.0)
        return shapely.intersection(p1, p2).area > 0.0

    nominal = mesh_rotation(g1.z, 0.0, g2.z, 0.0)
    if overlaps(nominal):
        raise ValueError("the gears overlap at their mesh phase")
    ends = []
    for direction in (1.0, -1.0):
        lo, hi = nominal, nominal + direction * math.pi / g2.z
        for _ in range(iterations):
            mid = (lo + hi) / 2.0
            if overlaps(mid):
                hi = mid
            else:
                lo = mid
        ends.append(lo)
    return (ends[0] - ends[1]) * radii(g2).r
