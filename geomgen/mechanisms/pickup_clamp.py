"""The clamp force the pick-up needs to carry its block (seed 001, eqs. 12-14), by each motion law.

The block rides between the two clamp plates from their closing to their opening: over the
return swing to upright, then down cylinder II's stroke.  The plates' friction, mu times the
clamp force on each, must carry the block's weight and inertia, m (a - g), shared by the two.
The least clamp force is then max |m (a - g)| / (2 mu) over that window.  Seed 001's eq. 14
writes the same balance with the whole weight on each plate; it is evaluated from the paper's
own F_ix and F_iy beside ours (``eq14_published``).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from geomgen.kinematics.fourbar import FourBar, solve_pose
from geomgen.kinematics.suction import G
from geomgen.mechanisms.pickup_cycle import segments, stage_values
from geomgen.params.pickup import PickupParams

SAMPLES = 1001
"""Samples per stage for the block's acceleration."""
PAPER = {"a_ix_m_s2": 39.91, "a_iy_m_s2": 13.80, "F_ix_N": 1.60, "F_iy_N": 0.71, "f_p_N": 7.07, "T1_s": 0.4}
"""Seed 001, section 3.3: the return's largest block accelerations, the forces and the clamp force."""


def _block_centre(p: PickupParams, fb: FourBar, branch: int, ph: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(n, 2) the gripped block's centre N, m, and (n,) the arm angle (rad), at the phases (deg)."""
    st = stage_values(p, ph)
    pose = solve_pose(fb, st["psi"], branch)
    if pose is None:
        raise ValueError("the four-bar is out of reach while it carries the block")
    ef = p.effector
    along = 60.0 + ef.body[1] + ef.plate_length - p.block.edge / 2.0 + st["ext"]
    return (pose["E"] + fb.arm_dir(st["psi"]) * along[:, None]) / 1000.0, st["psi"]


def _stages(p: PickupParams, fb: FourBar, branch: int, spans: list[tuple[float, float]]
            ) -> list[dict[str, np.ndarray]]:
    """The block's arm angle, velocity and acceleration (SI) inside each stage [a, b] deg of
    ``spans``, differenced within the stage only, so that a step in speed at its ends is not
    smeared into it."""
    phs = [np.linspace(a, b, SAMPLES) for a, b in spans]
    N, psi = _block_centre(p, fb, branch, np.concatenate(phs))
    out = []
    for k, ph in enumerate(phs):
        dt = p.cycle.T * (ph[1] - ph[0]) / 360.0
        v = np.gradient(N[k * SAMPLES:(k + 1) * SAMPLES], dt, axis=0, edge_order=2)
        out.append({"psi": psi[k * SAMPLES:(k + 1) * SAMPLES], "v": v,
                    "a": np.gradient(v, dt, axis=0, edge_order=2)})
    return out


def _arm_frame(vec: np.ndarray, psi: np.ndarray) -> np.ndarray:
    """(n, 2) vectors in the arm's frame: x across the arm (seed 001's F_ix), y along it toward E."""
    along = np.column_stack([np.sin(psi), -np.cos(psi)])
    across = np.column_stack([np.cos(psi), np.sin(psi)])
    return np.column_stack([np.einsum("ij,ij->i", vec, across), np.einsum("ij,ij->i", vec, along)])


def law_figures(p: PickupParams, fb: FourBar, branch: int) -> dict[str, Any]:
    """By the law of ``p``: the block's largest accelerations over the return (as seed 001 section
    3.3 takes them, in the arm's frame), and the least clamp force over the whole time it is held
    (the return, then cylinder II's lowering), with the phase where it is needed."""
    seg = {n: (a, b) for n, a, b in segments(p)}
    ret, low = _stages(p, fb, branch, [seg["return"], (seg["return"][1], seg["open"][0])])
    local = np.abs(_arm_frame(ret["a"], ret["psi"]))
    acc = np.vstack([ret["a"], low["a"]])
    ph = np.concatenate([np.linspace(*seg["return"], SAMPLES),
                         np.linspace(seg["return"][1], seg["open"][0], SAMPLES)])
    need = p.block.mass * np.hypot(acc[:, 0], acc[:, 1] + G) / (2.0 * p.block.mu)
    k = int(np.argmax(need))
    steps = [float(np.hypot(*ret["v"][0])), float(np.hypot(*(ret["v"][-1] - low["v"][0])))]
    jolts = max(steps) > 1e-3
    return {"law": p.motion.law, "return_s": p.cycle.T * p.cycle.return_fraction,
            "return_max_acceleration_m_s2": [float(local[:, 0].max()), float(local[:, 1].max())],
            "return_speed_steps_m_s": steps if jolts else [0.0, 0.0],
            "return_required_N": float(need[:SAMPLES].max()),
            "required_N": float(need[k]), "required_at_phase_deg": round(float(ph[k]), 2),
            "required_in_stage": "the return" if k < SAMPLES else "cylinder II's lowering",
            "max_acceleration_m_s2": float(np.hypot(acc[:, 0], acc[:, 1]).max()), "bounded": not jolts}


def eq14_published(p: PickupParams) -> dict[str, Any]:
    """Seed 001's eq. 14 from its own F_ix and F_iy, the block it weighed and its mu, over the
    arm angles of the return (0 to the tray angle): the largest, and the bound (|F|/2 + G) / mu."""
    G_b = p.block.mass * G
    th = np.radians(np.linspace(0.0, p.linkage.tray_angle, 3001))
    fx, fy = PAPER["F_ix_N"], PAPER["F_iy_N"]
    f = np.hypot(fx / 2 - G_b * np.sin(th), fy / 2 - G_b * np.cos(th)) / p.block.mu
    return {"F_ix_N": fx, "F_iy_N": fy, "m_kg": p.block.mass, "mu": p.block.mu, "f_p_N": float(f.max()),
            "bound_N": (math.hypot(fx, fy) / 2 + G_b) / p.block.mu,
            "implied_mass_kg": [fx / PAPER["a_ix_m_s2"], fy / PAPER["a_iy_m_s2"]], "published_f_p_N": PAPER["f_p_N"]}


def law_name(law: str) -> str:
    """'the paper's law' or 'the smooth law'."""
    return "the paper's law" if law == "paper" else f"the {law} law"


def clamp_metrics(p: PickupParams, fb: FourBar, branch: int) -> tuple[dict[str, Any], list[str]]:
    """metrics.clamp, and its failure if the finger cylinder cannot hold the block or crushes it."""
    ours = law_figures(p, fb, branch)
    other = "paper" if p.motion.law == "smooth" else "smooth"
    alt = law_figures(p.model_copy(update={"motion": p.motion.model_copy(update={"law": other})}), fb, branch)
    cyl, allow = p.effector.clamp_force, p.block.allowed_clamp_force
    holds = ours["bounded"] and cyl >= ours["required_N"]
    out = {**ours, "cylinder_N": cyl, "supply_MPa": p.effector.supply_pressure, "allowable_N": allow,
           "holds": holds, "within_allowable": cyl <= allow, "ok": holds and cyl <= allow, "other_law": alt,
           "eq14_published": eq14_published(p), "paper": dict(PAPER)}
    fails = []
    if not ours["bounded"]:
        st = ours["return_speed_steps_m_s"]
        fails.append(f"clamp: {law_name(p.motion.law)} starts and stops the swing with speed steps of "
                     f"{st[0]:.2f} and {st[1]:.2f} m/s at the block: no clamp force holds it through an instant "
                     f"step (between the steps it needs {ours['required_N']:.2f} N)")
    elif not holds:
        fails.append(f"clamp: the finger cylinder's {cyl:g} N is less than the {ours['required_N']:.2f} N the block "
                     f"needs ({law_name(p.motion.law)})")
    if cyl > allow:
        fails.append(f"clamp: the finger cylinder's {cyl:g} N is over the block's allowable {allow:g} N")
    return out, fails


def clamp_goal(c: dict[str, Any]) -> dict[str, Any]:
    """The goals table's row for the clamp."""
    return {"met": c["ok"], "value": c["cylinder_N"],
            "limit": f"{c['required_N']:.2f} to {c['allowable_N']:g}", "unit": "N",
            "source": "seed 001, eq. 14 and section 3.2 (the allowable 48 N)"}
