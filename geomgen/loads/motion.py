"""The parts' motion at the report's frames: positions, velocities and accelerations.

The mechanism's motion gives each part's pose at any phase.  Velocities and accelerations are
central differences of the poses at the frame's phase and ``STEP_DEG`` either side, in real
time (the phase runs uniformly over the cycle's period).  SI units throughout: m, s, rad.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from geomgen.mechanisms.assembly import Motion, Poses

STEP_DEG = 0.02
"""Phase step of the central differences, deg (their error is of the order of the step squared)."""


@dataclass(frozen=True)
class Kinematics:
    """Point and angle states at n frames of one cycle.

    Attributes:
        phases_deg: (n,) the frames' phases, deg.
        time_s: (n,) their times from the cycle's start, s.
        dt_dphase: seconds per degree of phase.
        poses: part -> its poses at the frames minus a step, at them and plus a step.
    """

    phases_deg: np.ndarray
    time_s: np.ndarray
    dt_dphase: float
    poses: tuple[dict[str, Poses], dict[str, Poses], dict[str, Poses]]
    _kept: dict[tuple[str, ...], tuple[np.ndarray, ...]] = field(default_factory=dict, init=False, repr=False,
                                                                compare=False)

    def stacked(self, part: str) -> tuple[np.ndarray, ...]:
        """(cos, sin, x, y), each (3, n): the part's turn and shift a step before, at and after
        the frames, stacked once."""
        key = ("stack", part)
        if key not in self._kept:
            ps = [p[part] for p in self.poses]
            shared = ("stack", *(str(id(p)) for p in ps))     # parts that ride together share their poses
            if shared not in self._kept:
                self._kept[shared] = (np.stack([p.cos_sin[0] for p in ps]), np.stack([p.cos_sin[1] for p in ps]),
                                      np.stack([p.translate[:, 0] for p in ps]),
                                      np.stack([p.translate[:, 1] for p in ps]))
            self._kept[key] = self._kept[shared]
        return self._kept[key]

    @property
    def h(self) -> float:
        """The differences' time step, s."""
        return STEP_DEG * self.dt_dphase

    def has(self, part: str) -> bool:
        """Whether the motion places ``part``."""
        return part in self.poses[1]

    def point(self, part: str, local_mm: tuple[float, float] | np.ndarray) -> tuple[np.ndarray, ...]:
        """(position, velocity, acceleration), each (n, 2) in m, m/s, m/s^2, of a point fixed in
        ``part`` at ``local_mm`` (its frame, mm; (2,) or (n, 2) for a point that moves in it)."""
        before, at, after = (self._row(part, local_mm, k) for k in range(3))
        h = self.h
        return at, (after - before) / (2 * h), (after - 2 * at + before) / h ** 2

    def position(self, part: str, local_mm: tuple[float, float] | np.ndarray) -> np.ndarray:
        """(n, 2) m: ``point``'s position alone, of the point of ``part`` at ``local_mm``."""
        return self._row(part, local_mm, 1)

    def velocity(self, part: str, local_mm: tuple[float, float] | np.ndarray) -> np.ndarray:
        """(n, 2) m/s: ``point``'s velocity alone, of the point of ``part`` at ``local_mm``."""
        return (self._row(part, local_mm, 2) - self._row(part, local_mm, 0)) / (2 * self.h)

    def _row(self, part: str, local_mm: tuple[float, float] | np.ndarray, k: int) -> np.ndarray:
        """(n, 2) m: the point a step before (``k`` 0), at (1) or after (2) the frames."""
        c, s, tx, ty = (v[k] for v in self.stacked(part))
        xy = np.asarray(local_mm, dtype=float)
        x, y = (xy[0], xy[1]) if xy.ndim == 1 else (xy[:, 0], xy[:, 1])
        return np.stack([c * x - s * y + tx, s * x + c * y + ty], axis=-1) * 1e-3

    def angle(self, part: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(angle rad, angular velocity rad/s, angular acceleration rad/s^2) about z, each (n,);
        read-only, computed once per pose that parts share."""
        key = ("angle", part)
        if key not in self._kept:
            shared = ("angle", *(str(id(p[part])) for p in self.poses))     # parts that ride together
            if shared not in self._kept:
                a = [np.radians(p[part].rotate_z) for p in self.poses]
                h = self.h
                d1 = np.angle(np.exp(1j * (a[2] - a[0])))             # unwrapped across +-180 deg
                d2 = np.angle(np.exp(1j * (a[2] - a[1]))) - np.angle(np.exp(1j * (a[1] - a[0])))
                out = (a[1], d1 / (2 * h), d2 / h ** 2)
                for v in out:
                    v.flags.writeable = False
                self._kept[shared] = out
            self._kept[key] = self._kept[shared]
        a1, w, alpha = self._kept[key]
        return a1, w, alpha

    def relative(self, part: str, of: str, local_mm: tuple[float, float], k: int = 1) -> np.ndarray:
        """(n, 2) mm: a point of ``part`` (its frame) in the frame of ``of`` at the frames
        (``k`` 1), or a step before (0) or after (2) them."""
        world = world_point(self.poses[k][part], local_mm)
        return local_point(self.poses[k][of], world)


def world_point(p: Poses, local_mm: tuple[float, float] | np.ndarray) -> np.ndarray:
    """(n, 2) mm: a point of a part's frame (mm, (2,) or (n, 2)) in the machine frame."""
    c, s = p.cos_sin
    xy = np.broadcast_to(np.asarray(local_mm, dtype=float), (len(c), 2))
    return np.column_stack([c * xy[:, 0] - s * xy[:, 1] + p.translate[:, 0],
                            s * xy[:, 0] + c * xy[:, 1] + p.translate[:, 1]])


def local_point(p: Poses, world_mm: np.ndarray) -> np.ndarray:
    """(n, 2) mm: points of the machine frame (n, 2) mm in a part's frame."""
    c, s = p.cos_sin
    d = world_mm - p.translate[:, :2]
    return np.column_stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]])


def kinematics(motion: Motion, cycle_deg: float, period_s: float, frames: int = 181) -> Kinematics:
    """The motion at ``frames`` phases evenly over the cycle, both ends included (the USD's
    time codes), with the steps either side for the differences."""
    phases = np.linspace(0.0, cycle_deg, frames)
    poses = tuple(motion(phases + k * STEP_DEG) for k in (-1, 0, 1))
    dt = period_s / cycle_deg
    return Kinematics(phases, phases * dt, dt, poses)           # type: ignore[arg-type]
