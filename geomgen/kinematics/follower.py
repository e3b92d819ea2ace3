"""The planter's follower train as one degree of freedom: what the cam must push with.

The push rod's displacement s drives the back duckbill (turning -theta1(s) about C) and,
through pin E in the slot, the front duckbill (turning theta2(theta1) about D).  With the
rod's mass m and each turning group's moment of inertia about its pivot, the train's
kinetic energy is M(s) s'^2 / 2, M = m + I_b theta1'(s)^2 + I_f theta2'(s)^2, and
Lagrange's equation gives the force along the rod that the motion needs:

    N = M s'' + M'(s) s'^2 / 2 - Q_body + Q_spring

where s' and s'' are the time derivatives the cam law sets (omega dh/dphi, omega^2
d2h/dphi2), Q_body the generalised force of gravity and of the arm's own acceleration
(it rides on the carrier, so its frame accelerates by -omega^2 B), and Q_spring = F dl/ds
the spring's.  The roller stays on the cam while N > 0.  SI units inside (kg, m, s, N);
lengths in and out in mm.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from geomgen.kinematics import planter as kin

G = 9.81
"""Gravity, m/s^2."""


@dataclass(frozen=True)
class Group:
    """A rigid group turning about a pivot: mass (kg), moment of inertia about the pivot
    (kg m^2), and its centre of mass from the pivot at closed (mm, arm frame)."""

    mass: float
    inertia: float
    centre_mm: tuple[float, float]


def _rot(angle: np.ndarray, v: tuple[float, float]) -> np.ndarray:
    """v (mm) turned counter-clockwise by each angle (n,) rad: (n, 2)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.column_stack([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def jacobians(g: kin.ArmGeometry, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(theta1, theta2, dtheta1/ds, dtheta2/ds) at roller positions s (n,) mm; rad and rad/mm."""
    th1 = kin.theta1(g, s)
    th2 = kin.theta2(g, th1)
    u = (g.C[0] - s - g.L1) / g.L2
    j1 = 1.0 / (g.L2 * np.sqrt(np.maximum(1.0 - u * u, 1e-12)))
    h = 1e-6
    dth2 = (kin.theta2(g, th1 + h) - kin.theta2(g, th1 - h)) / (2.0 * h)
    return th1, th2, j1, dth2 * j1


def rod_force(g: kin.ArmGeometry, *, s: np.ndarray, h1: np.ndarray, h2: np.ndarray, omega: float,
              accel_frame: np.ndarray, rod_mass: float, back: Group, front: Group,
              spring: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """The force (N) along the rod that the cam must push with at each sampled phase.

    Args:
        g: the linkage.  s: roller position (n,) mm; h1, h2: its derivatives by phase,
            mm/rad and mm/rad^2.  omega: carrier speed, rad/s.
        accel_frame: (n, 2) the arm frame's acceleration, m/s^2 (gravity is added here).
        rod_mass: kg.  back, front: the groups about C and D.
        spring: (n,) the spring's generalised force along s, N (resisting the opening), or None.

    Returns:
        ``inertia`` (M s'' + M' s'^2 / 2), ``body`` (Q_body), ``spring``, ``total`` (N), each
        (n,) N, and ``dl_ds`` is left to the caller (see ``spring_lever``).
    """
    th1, th2, j1, j2 = jacobians(g, s)

    def mass(j1: np.ndarray, j2: np.ndarray) -> np.ndarray:
        """The train's mass along s, kg (the turns per s in rad/m)."""
        return rod_mass + back.inertia * (j1 * 1e3) ** 2 + front.inertia * (j2 * 1e3) ** 2

    M = mass(j1, j2)
    h = 1e-4                                   # mm: M'(s) by central differences in s itself
    _, _, j1p, j2p = jacobians(g, s + h)
    _, _, j1m, j2m = jacobians(g, s - h)
    dM = (mass(j1p, j2p) - mass(j1m, j2m)) / (2.0 * h * 1e-3)                          # kg/m
    sdot, sddot = omega * h1 * 1e-3, omega ** 2 * h2 * 1e-3                           # m/s, m/s^2
    inertia = M * sddot + 0.5 * dM * sdot ** 2
    f = np.column_stack([np.zeros(len(s)), np.full(len(s), -G)]) - accel_frame       # per kg, in the arm frame
    # where each group's centre goes per unit s: turned +90 deg times its turn per s
    rb = _rot(-th1, back.centre_mm) * 1e-3
    rf = _rot(th2, front.centre_mm) * 1e-3
    dback = -(j1 * 1e3)[:, None] * np.column_stack([-rb[:, 1], rb[:, 0]])
    dfront = (j2 * 1e3)[:, None] * np.column_stack([-rf[:, 1], rf[:, 0]])
    body = rod_mass * f[:, 0] + back.mass * np.sum(f * dback, axis=1) + front.mass * np.sum(f * dfront, axis=1)
    sp = np.zeros(len(s)) if spring is None else spring
    return {"inertia": inertia, "body": body, "spring": sp, "total": inertia - body + sp}


def anchor_path(g: kin.ArmGeometry, s: np.ndarray, fixed_mm: tuple[float, float],
                lever_mm: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    """(length l (n,) mm, dl/ds (n,)) of a spring from a point fixed to the arm to a point
    on the back lever (from C, at closed), at roller positions s (n,) mm."""
    th1, _, j1, _ = jacobians(g, s)
    v = _rot(-th1, lever_mm)
    p = np.asarray(g.C) + v
    d = p - np.asarray(fixed_mm)
    length = np.hypot(d[:, 0], d[:, 1])
    dp = -j1[:, None] * np.column_stack([-v[:, 1], v[:, 0]])
    return length, np.sum(d * dp, axis=1) / length


def tau_wahl(force: float | np.ndarray, coil_d: float, wire_d: float) -> float | np.ndarray:
    """Shear stress (MPa) in a helical spring's wire: 8 F D k_w / (pi d^3), Wahl's
    k_w = (4C - 1)/(4C - 4) + 0.615 / C, C = D / d (N, mm)."""
    c = coil_d / wire_d
    kw = (4.0 * c - 1.0) / (4.0 * c - 4.0) + 0.615 / c
    return 8.0 * np.asarray(force) * coil_d * kw / (math.pi * wire_d ** 3)


def rate(shear_modulus: float, wire_d: float, coil_d: float, active: float) -> float:
    """Spring rate (N/mm): G d^4 / (8 D^3 n), G in MPa, d and D in mm."""
    return shear_modulus * wire_d ** 4 / (8.0 * coil_d ** 3 * active)
