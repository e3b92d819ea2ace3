"""The mechanism's load paths: what each joint, mesh, contact and drive can transmit.

A ``Link`` acts on part ``b`` at a point, with its reaction on part ``a`` (or the frame); the
wrenches it can carry are spanned by its ``basis``: (fx, fy, mz) vectors about the point, one
per unknown.  A pin carries any force, a slot or a contact a force along its normal, a guide a
normal force and a moment, a gear mesh its tangential force (its radial force, tan(alpha_w)
times that, is added by the solver), a rotary drive a torque, and a linear actuator (a
cylinder and its rod) everything.  SI units: m, N, N m.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from geomgen.loads.motion import Kinematics

KINDS = ("pin", "slot", "guide", "contact", "mesh", "torque", "actuator")


@dataclass(frozen=True)
class Friction:
    """A joint's friction: coefficient ``mu`` (a bearing's at its bore), the radius it acts at
    (m; 0 for a slide, whose friction acts along the slide), and where the figure is from."""

    mu: float
    radius_m: float
    source: str


@dataclass(frozen=True)
class Link:
    """One load path between two parts at n frames.

    Attributes:
        name: the joint's name (a row of ``manufacturing.joints``), or the mesh's or drive's.
        kind: one of ``KINDS``.
        a, b: the part holding it (``"frame"`` for the machine's frame) and the part it acts on.
        point: (n, 2) where it acts, m, machine frame.
        basis: (n, k, 3) the unit wrenches (fx, fy, mz) on ``b`` it may carry.
        friction: its friction, or None.
        radial: for a mesh, (n, 2) the unit vector from ``a``'s centre to ``b``'s, and
            ``tan_alpha`` the tangent of its working pressure angle.
    """

    name: str
    kind: str
    a: str
    b: str
    point: np.ndarray
    basis: np.ndarray
    friction: Friction | None = None
    radial: np.ndarray | None = None
    tan_alpha: float = 0.0

    @property
    def drive(self) -> bool:
        """Whether it is a drive (a torque or an actuator): its wrench does work."""
        return self.kind in ("torque", "actuator")


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v, axis=1, keepdims=True)
    return v / np.where(n > 0, n, 1.0)


def _forces(*dirs: np.ndarray) -> np.ndarray:
    """(n, k, 3) basis from k force directions (n, 2) (no moment)."""
    return np.stack([np.column_stack([d[:, 0], d[:, 1], np.zeros(len(d))]) for d in dirs], axis=1)


def pin(kin: Kinematics, name: str, a: str, b: str, at: tuple[str, tuple[float, float]],
        friction: Friction | None = None) -> Link:
    """A pin or a bearing at the point ``at`` = (part, its local (x, y) mm)."""
    p = kin.position(*at)
    n = len(p)
    ex, ey = np.tile([1.0, 0.0], (n, 1)), np.tile([0.0, 1.0], (n, 1))
    return Link(name, "pin", a, b, p, _forces(ex, ey), friction)


def slide_direction(kin: Kinematics, a: str, at: tuple[str, tuple[float, float]]) -> np.ndarray:
    """(n, 2) unit direction, machine frame, in which the point ``at`` moves relative to part
    ``a``: its velocity in ``a``'s frame where it moves, else the main axis of its path there
    (a straight slot while the pin dwells)."""
    local = [kin.relative(at[0], a, at[1], k) for k in range(3)]
    v = local[2] - local[0]
    centred = local[1] - local[1].mean(axis=0)
    axis = np.linalg.svd(centred, full_matrices=False)[2][0] if np.ptp(centred) > 0 else np.array([1.0, 0.0])
    moving = np.linalg.norm(v, axis=1) > 1e-9
    d = np.where(moving[:, None], v, np.where((v @ axis)[:, None] >= 0, axis, -axis))
    c, s = kin.poses[1][a].cos_sin
    d = _unit(d)
    return np.column_stack([c * d[:, 0] - s * d[:, 1], s * d[:, 0] + c * d[:, 1]])


def _normal(d: np.ndarray) -> np.ndarray:
    return np.column_stack([-d[:, 1], d[:, 0]])


def slot(kin: Kinematics, name: str, a: str, b: str, at: tuple[str, tuple[float, float]],
         friction: Friction | None = None, kind: str = "slot") -> Link:
    """A pin of ``b`` (at ``at``) in a slot or on a profile of ``a``: a force normal to its path
    in ``a`` (a cam's contact normal passes through its roller's centre)."""
    p = kin.position(*at)
    d = slide_direction(kin, a if at[0] != a else b, at)
    return Link(name, kind, a, b, p, _forces(_normal(d)), friction)


def guide(kin: Kinematics, name: str, a: str, b: str, at: tuple[str, tuple[float, float]],
          friction: Friction | None = None) -> Link:
    """A slider of ``b`` in a straight guide of ``a``: a normal force and a moment at ``at``
    (a point of ``a`` or of ``b``; its path in the other part gives the slide's direction)."""
    p = kin.position(*at)
    nrm = _normal(slide_direction(kin, a if at[0] != a else b, at))
    basis = np.concatenate([_forces(nrm), np.tile([0.0, 0.0, 1.0], (len(p), 1, 1))], axis=1)
    return Link(name, "guide", a, b, p, basis, friction)


def mesh(kin: Kinematics, name: str, a: str, b: str, r_a_mm: float, r_b_mm: float, alpha_w: float) -> Link:
    """Two external spur gears (parts ``a`` and ``b``, their frames at their axes) meshing at
    their pitch point: the tangential force there; pitch radii in mm, working pressure angle rad."""
    ca, cb = kin.position(a, (0.0, 0.0)), kin.position(b, (0.0, 0.0))
    u = _unit(cb - ca)
    p = ca + u * (np.linalg.norm(cb - ca, axis=1, keepdims=True) * r_a_mm / (r_a_mm + r_b_mm))
    return Link(name, "mesh", a, b, p, _forces(_normal(u)), radial=u, tan_alpha=float(np.tan(alpha_w)))


def torque(kin: Kinematics, name: str, a: str, b: str, at: tuple[str, tuple[float, float]]) -> Link:
    """A rotary drive: a torque on ``b`` about the point ``at``."""
    p = kin.position(*at)
    return Link(name, "torque", a, b, p, np.tile(np.eye(3)[2], (len(p), 1, 1)))


def actuator(kin: Kinematics, name: str, a: str, b: str, at: tuple[str, tuple[float, float]]) -> Link:
    """A linear actuator (a cylinder's barrel ``a`` and rod ``b``): it holds the rod in the
    barrel and drives it, so it carries any wrench; its axial force is the drive's."""
    p = kin.position(*at)
    return Link(name, "actuator", a, b, p, np.tile(np.eye(3), (len(p), 1, 1)))


def joint_links(kin: Kinematics, joint, friction: Friction | None) -> list[Link]:
    """The link of a revolute or slider joint (``geomgen.joints.model.Joint``) from its seats:
    a pin at its axis; a pin in a slot or a roller on a cam (one seat) a force normal to the
    pin's path in the part holding the slot; a slider on two or more seats (a rod on guide
    pins) a guide.  A fixed joint has none (its parts are one body).

    Raises:
        ValueError: a revolute or slider joint with no seat.
    """
    if joint.kind == "fixed":
        return []
    if not joint.seats:
        raise ValueError(f"joint {joint.joint!r} has no seat to place its load at")
    seat = joint.seats[-1]
    at = (seat.part, seat.centre)
    if joint.kind == "revolute":
        return [pin(kin, joint.joint, joint.parts[1], joint.parts[0], at, friction)]
    if len(joint.seats) == 1:
        return [slot(kin, joint.joint, seat.in_part, seat.part, at, friction)]
    return [guide(kin, joint.joint, seat.part, seat.in_part, (seat.part, joint.seats[0].centre), friction)]
