"""The pick-up's load paths: the four-bar's pins, cylinder I on its clevis pin and its rod on the
lever's pin L, the rod driven in its barrel; cylinder II lowering the finger cylinder, whose jaws
hold the clamp plates; and the gripped block, carried from the grip to the release."""

from __future__ import annotations

import numpy as np

from geomgen.loads import links as lk
from geomgen.loads.analysis import LoadModel
from geomgen.loads.checks import SCREWS_NOT_CHECKED
from geomgen.loads.elements import CylinderDuty, PrintedSupport, Strut
from geomgen.loads.friction import joint_friction
from geomgen.loads.motion import Kinematics
from geomgen.loads.solver import GRAVITY, Load
from geomgen.mechanisms.assembly import Assembly, part_windows
from geomgen.params.pickup import PickupParams

DRIVE = "cylinder I's rod in its barrel"
ACTUATORS = {"cylinder I's rod in its barrel": ("cylinder_I", "cylinder_I_rod"),
             "finger cylinder on cylinder II's rod": ("cylinder_II", "finger_cylinder"),
             "left clamp plate on its jaw": ("finger_cylinder", "clamp_plate_left"),
             "right clamp plate on its jaw": ("finger_cylinder", "clamp_plate_right")}
"""The joints a cylinder drives: (barrel or body, what it moves).  Cylinder I is the input; cylinder
II's drop stroke and the finger cylinder's jaws are the others."""


def load_model(assembly: Assembly, p: PickupParams, kin: Kinematics, ideal: bool) -> LoadModel:
    """The links and loads at the frames of ``kin`` (``geomgen.loads.analysis.LoadModel``)."""
    lp = p.loads
    out: list[lk.Link] = []
    for j in assembly.joints:
        if j.joint in ACTUATORS:
            a, b = ACTUATORS[j.joint]
            out.append(lk.actuator(kin, j.joint, a, b, (b, (0.0, 0.0))))
        else:
            out += lk.joint_links(kin, j, joint_friction(j, lp.bearing_friction, lp.plain_friction))
    loads: list[Load] = []
    notes = ["Cylinder I drives the crank through its lever; cylinder II and the finger cylinder are driven "
             "too: each is held in its guide and its force is what the motion needs of it.",
             "The cylinders' and rod end's masses are estimated: their envelopes at the density of aluminium "
             "(no catalogue mass is held)."]
    if not ideal:
        loads, note = block_loads(assembly, p, kin)
        notes.append(note)
    return LoadModel(out, loads, DRIVE, "cylinder_I_rod", "cylinder I's axis, from its clevis pin P to pin L",
                     "force", notes=tuple(notes), elements=_elements(assembly, p, kin),
                     not_checked=(SCREWS_NOT_CHECKED,
                                  "cylinder II's rod and guide and the finger cylinder's jaws: their makers' ratings "
                                  "are not held (manufacturing.joints[] gives their peak loads)",
                                  "the rod end's spherical bearing (ISO 12240-4): its maker's rating is not held"))


def _elements(assembly: Assembly, p: PickupParams, kin: Kinematics) -> tuple:
    """Cylinder I's force at the supply pressure, its rod as a strut from pin P to pin L at full
    stroke, and the printed pads under the clamp force."""
    from geomgen.mechanisms.pickup_drive import pick_cylinder
    c, _ = pick_cylinder(p)
    P = kin.position("cylinder_I", (0.0, 0.0))
    L = kin.position("cylinder_I_rod", (0.0, 0.0))
    span = float(np.linalg.norm(L - P, axis=1).max()) * 1e3
    out: list = [CylinderDuty(DRIVE, "cylinder_I", c.bore, c.MM, p.effector.supply_pressure),
                 Strut("cylinder_I_rod", (DRIVE,), span, c.MM, 0.0, "stainless steel", "pinned-pinned",
                       f"cylinder I's rod, as a column from pin P to pin L at its longest ({span:.1f} mm)")]
    for side in ("left", "right"):
        pad = assembly.part(f"pad_{side}")
        ext = np.sort(np.ptp(pad.vertices, axis=0))
        out.append(PrintedSupport(pad.name, p.effector.clamp_force, float(ext[1] * ext[2]), "TPU",
                                  "face pressure under the clamp force at the supply pressure"))
    return tuple(out)


def block_loads(assembly: Assembly, p: PickupParams, kin: Kinematics) -> tuple[list[Load], str]:
    """The gripped block's weight and inertia, -m (a - g) at its centre, half on each clamp
    plate, while it is held."""
    start, end = part_windows(assembly).get("gripped_block", (0.0, 0.0))
    held = (kin.phases_deg >= start) & (kin.phases_deg < end)
    c, _, acc = kin.point("gripped_block", (0.0, 0.0))
    force = -p.block.mass * (acc - GRAVITY) * held[:, None]
    loads = [Load("the gripped block", f"clamp_plate_{side}", 0.5 * force, c, external=True)
             for side in ("left", "right")]
    return loads, (f"The gripped block ({p.block.mass:g} kg, [block] mass) loads the clamp plates with its "
                   f"weight and inertia from {start:g} to {end:g} deg, half on each.")
