"""The needle manifold: an air-distribution tube on the z axis with radial suction needles."""

from __future__ import annotations

from typing import Any

import manifold3d as m3d
import numpy as np

from geomgen.memo import memo
from geomgen.parts.shape import Primitive, Rod, Shape, StockCut
from geomgen.parts.solid import Part, cylinder_x, cylinder_z, part_from_manifold

REF_REACH = 2.0
"""How far past the tube's outside the reference needles' bores run, mm (``needle_manifold_part``)."""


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
    _fits(r_out, rn_out, L, cap, d_bore, D_x)
    solid = cylinder_z(r_out, z0, z1, tol)
    for z in needle_z:
        solid = solid + cylinder_x(rn_out, 0.0, L, tol, z=z)
    cut = cylinder_z(r_in, z0 - 1.0, z1 + 1.0, tol)
    for z in needle_z:
        cut = cut + cylinder_x(rn_in, 0.0, L - cap, tol, z=z)
        cut = cut + cylinder_x(D_x / 2.0, L - cap - 1.0, L + 1.0, tol, z=z)
    return solid - cut


def _fits(r_out: float, rn_out: float, L: float, cap: float, d_bore: float, D_x: float) -> None:
    if L - cap <= r_out:
        raise ValueError("needles too short to leave the manifold tube")
    if rn_out >= r_out:
        raise ValueError("needle wider than the manifold tube")
    if D_x >= d_bore:
        raise ValueError("suction hole wider than the needle bore")


def needle_manifold_part(*, d_inner: float, wall: float, z0: float, z1: float, needle_z: list[float],
                         L: float, d_bore: float, needle_wall: float, cap: float, D_x: float, tol: float,
                         color: tuple[float, float, float]) -> Part:
    """``needle_manifold`` as a part with its exact shape (``needle_manifold_shape``); same
    arguments, mm.

    Its mesh is that of reference needles whose bores end ``REF_REACH`` past the tube, with
    the vertices of the tips (every vertex past the tube: the needles meet the tube within its
    radius, and the bores' and holes' ends lie in the tips) moved along x to the needles'
    length.  Past the tube a needle is a prism along x, so this is the solid the booleans give
    for that length, facet for facet; only the reference is built by booleans, once for every
    length (a designer dragging the length waits for no boolean).

    Raises:
        ValueError: the needles do not fit the manifold.
    """
    r_out = d_inner / 2.0 + wall
    _fits(r_out, d_bore / 2.0 + needle_wall, L, cap, d_bore, D_x)
    dims: dict[str, Any] = dict(d_inner=d_inner, wall=wall, z0=z0, z1=z1, needle_z=needle_z, d_bore=d_bore,
                                needle_wall=needle_wall, cap=cap, D_x=D_x)
    ref_L = r_out + cap + REF_REACH
    ref = _reference(tol, color, ref_L, **dims)
    verts = np.array(ref.vertices)
    verts[verts[:, 0] > r_out + REF_REACH / 4.0, 0] += L - ref_L
    tri = verts[ref.faces]
    volume = float(np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum()) / 6.0
    return Part(name="manifold", vertices=verts, faces=ref.faces, profile=None, thickness=0.0, color=color,
                kind="manifold", volume=volume, dxf=False, shape=needle_manifold_shape(L=L, **dims))


@memo(maxsize=8)
def _reference(tol: float, color: tuple[float, float, float], L: float, **dims: Any) -> Part:
    return part_from_manifold("manifold", needle_manifold(L=L, tol=tol, **dims), profile=None, thickness=0.0,
                              color=color, kind="manifold")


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
