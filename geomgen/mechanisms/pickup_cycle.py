"""The pick-up device's cycle: its stages over the phase, and the law the arm swings by.

Two laws for the return (pick-up to upright) and the swing back, set by ``[motion] law``:

- ``smooth``: the arm's angle follows a cycloidal stroke over each swing, so that it starts
  and stops at rest with a finite acceleration;
- ``paper``: the crank turns at a constant speed through its swing, the law seed 001's eqs.
  6-8 write with phi(t) over the return time T1 (section 3.3 takes T1 = 0.4 s of T = 1 s).
  Its start and stop are steps in speed.

Everything else (closing, lowering, opening, lifting) is cycloidal.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from geomgen.kinematics.fourbar import FourBar, arm_angle_at_crank, solve_pose, working_range
from geomgen.params.errors import GeometryError
from geomgen.params.pickup import PickupParams

BRANCH_JUMP_DEG = 5.0
"""Largest crank step between neighbouring working poses that still counts as continuous, deg."""


def four_bar(p: PickupParams) -> FourBar:
    """The template's four-bar (frame leaning away from the tray)."""
    lk = p.linkage
    return FourBar(lk.l1, lk.l2, lk.l3, lk.l4, lk.l5, -math.radians(lk.theta2))


def check_linkage(p: PickupParams, fb: FourBar, psi_pick: float) -> tuple[int, dict]:
    """The assembly branch and its working poses; the template's branch if it holds.

    Raises:
        GeometryError: the four-bar does not reach both poses, or the requested branch folds.
    """
    lk = p.linkage
    try:
        branch, working = working_range(fb, psi_pick, 0.0)
    except ValueError as exc:
        raise GeometryError(str(exc), key="linkage.l1",
                            allowed="link lengths that close ABCD at both poses") from None
    if lk.branch and lk.branch != branch:
        forced = solve_pose(fb, working["psi"], lk.branch)
        if forced is None or np.any(np.abs(np.angle(np.exp(1j * np.diff(forced["phi"]))))
                                    >= math.radians(BRANCH_JUMP_DEG)):
            raise GeometryError("the requested branch does not hold both poses with continuous crank motion",
                                key="linkage.branch", allowed=f"0 or {branch}")
        branch, working = lk.branch, forced
    return branch, working


def segments(p: PickupParams) -> list[tuple[str, float, float]]:
    """(name, start, end) of each stage of the cycle, deg of phase."""
    c = p.cycle
    names = [("close", c.close_fraction), ("return", c.return_fraction), ("lower", c.lower_fraction),
             ("open", c.open_fraction), ("lift", c.lift_fraction)]
    rest = 1.0 - sum(f for _, f in names)
    if rest <= 0.02:
        raise GeometryError("the cycle's stages leave no time to swing back", key="cycle.return_fraction",
                            allowed="close + return + lower + open + lift fractions < 0.98")
    out, t = [], 0.0
    for name, f in names + [("swing_back", rest)]:
        out.append((name, 360.0 * t, 360.0 * (t + f)))
        t += f
    return out


def _progress(phase: np.ndarray, start: float, end: float) -> np.ndarray:
    """Cycloidal 0..1 progress of a stage at each phase (0 before, 1 after): the lift of
    ``law("cycloidal", u)`` alone."""
    u = np.clip((phase - start) / (end - start), 0.0, 1.0)
    tp = 2.0 * np.pi
    return u - np.sin(tp * u) / tp


def _linear(phase: np.ndarray, start: float, end: float) -> np.ndarray:
    """Uniform 0..1 progress of a stage at each phase (0 before, 1 after)."""
    return np.clip((phase - start) / (end - start), 0.0, 1.0)


@lru_cache(maxsize=64)
def _crank_ends(fb: FourBar, psi_pick: float, forced: int) -> tuple[int, float, float]:
    """The branch and the crank angles (rad, unwrapped) at pick-up and upright."""
    branch, working = working_range(fb, psi_pick, 0.0)
    branch = forced or branch
    phi = np.unwrap(solve_pose(fb, working["psi"], branch)["phi"])      # type: ignore[index]
    return branch, float(phi[0]), float(phi[-1])


def arm_angles(p: PickupParams, ph: np.ndarray, seg: dict[str, tuple[float, float]]) -> np.ndarray:
    """The arm angle psi (rad) at each phase (deg, in [0, 360)), by ``[motion] law``."""
    psi_pick = math.radians(p.linkage.tray_angle)
    if p.motion.law == "smooth":
        swing = _progress(ph, *seg["return"]) - _progress(ph, *seg["swing_back"])
        return psi_pick * (1.0 - swing)
    fb = four_bar(p)
    branch, phi_pick, phi_up = _crank_ends(fb, psi_pick, p.linkage.branch)
    swing = _linear(ph, *seg["return"]) - _linear(ph, *seg["swing_back"])
    return arm_angle_at_crank(fb, phi_pick + (phi_up - phi_pick) * swing, branch, psi_pick)


def stage_values(p: PickupParams, phase_deg: np.ndarray) -> dict[str, np.ndarray]:
    """Arm angle psi (rad), cylinder II extension (mm), plate gap (mm) and whether the block is held."""
    ph = np.asarray(phase_deg, dtype=float) % 360.0
    seg = {n: (a, b) for n, a, b in segments(p)}
    psi = arm_angles(p, ph, seg)
    ext = p.effector.drop_stroke * (_progress(ph, *seg["lower"]) - _progress(ph, *seg["lift"]))
    g_open = p.effector.open_gap[1]
    g_grip = p.block.edge + 2.0 * p.effector.pad
    closing = _progress(ph, *seg["close"]) - _progress(ph, *seg["open"])
    gap = g_open - (g_open - g_grip) * closing
    held = (ph >= seg["close"][1]) & (ph < seg["open"][0])
    return {"psi": psi, "ext": ext, "gap": gap, "held": held}
