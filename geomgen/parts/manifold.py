"""The needle manifold: an air-distribution tube on the z axis with radial suction needles."""

from __future__ import annotations

import manifold3d as m3d

from geomgen.parts.shape import Primitive, Rod, Shape, StockCut
from geomgen.parts.solid import cylinder_x, cylinder_z


def needle_manifold(*, d_inner: float, wall: float, z0: float, z1: float, needle_z: list[float],
                    L: float, d_bore: float, needle_wall: float, cap: float, D_x: float,
                    tol: float) -> m3d.Manifold:
    """The tube from z0 to z1 (mm) with a needle along +x at each of ``needle_z``.

    Each needle is a tube of bore ``d_bore`` and wall ``needle_wall`` from the manifold
    axis to the tip at x = L; a cap ``cap`` thick closes the tip but for the suction
    hole of diameter ``D_x``.  The tube's bore opens into every needle's bore.

    Raises:
        ValueError: the needle does not reach out of the tube, or its parts do not fit.
    """
    r_in, r_out = d_inner / 2.0, d_inner / 2.0 + wall
    rn_in, rn_out = d_bore / 2.0, d_bore / 2.0 + needle_wall
    if L - cap <= r_out:
        raise ValueError("needles too short to leave the manifold tube")
    if rn_out >= r_out:
        raise ValueError("needle wider than the manifold tube")
    if D_x >= d_bore:
        raise ValueError("suction hole wider than the needle bore")
    solid = cylinder_z(r_out, z0, z1, tol)
    for z in needle_z:
        solid = solid + cylinder_x(rn_out, 0.0, L, tol, z=z)
    cut = cylinder_z(r_in, z0 - 1.0, z1 + 1.0, tol)
    for z in needle_z:
        cut = cut + cylinder_x(rn_in, 0.0, L - cap, tol, z=z)
        cut = cut + cylinder_x(D_x / 2.0, L - cap - 1.0, L + 1.0, tol, z=z)
    return solid - cut


def needle_manifold_shape(*, d_inner: float, wall: float, z0: float, z1: float, needle_z: list[float],
                          L: float, d_bore: float, needle_wall: float, cap: float, D_x: float) -> Shape:
    """The exact solid of ``needle_manifold`` with what the workshop cuts it from.

    The tube is cut from tube stock and drilled for the needles; each needle is cut from
    thinner tube, pushed through its hole to the bore and closed at the tip by a cap
    with the suction hole.  Same arguments as ``needle_manifold`` (mm).
    """
    r_in, r_out = d_inner / 2.0, d_inner / 2.0 + wall
    rn_in, rn_out = d_bore / 2.0, d_bore / 2.0 + needle_wall
    zs = ", ".join(f"{z:g}" for z in needle_z)
    tube = StockCut(f"tube D{2 * r_out:g} x {wall:g}", z1 - z0,
                    (f"{len(needle_z)} radial holes D{2 * rn_out:g} through one wall, in line, "
                     f"at z = {zs} mm from the tube's middle",))
    needle = StockCut(f"tube D{2 * rn_out:g} x {needle_wall:g}", L - r_in,
                      (f"tip closed by a {cap:g} mm cap with a D{D_x:g} suction hole; "
                       f"tip {L:g} mm from the manifold axis",))
    add: list[Primitive] = [Rod(r_out, (0.0, 0.0, z0), (0.0, 0.0, z1), tube)]
    add += [Rod(rn_out, (0.0, 0.0, z), (L, 0.0, z), needle) for z in needle_z]
    cut: list[Primitive] = [Rod(r_in, (0.0, 0.0, z0 - 1.0), (0.0, 0.0, z1 + 1.0))]
    for z in needle_z:
        cut += [Rod(rn_in, (0.0, 0.0, z), (L - cap, 0.0, z)),
                Rod(D_x / 2.0, (L - cap - 1.0, 0.0, z), (L + 1.0, 0.0, z))]
    return Shape(tuple(add), tuple(cut))
