"""The loads over one cycle: each body's Newton-Euler balance, the links' loads, the drive.

``analyse`` takes a built assembly and its mechanism's load model (its links, its spring and
its external loads), solves the bodies at the USD's frames (``motion.kinematics``), adds the
gear meshes' radial forces and, unless ideal, the friction of every pin, bearing and slide
from the first solution, and solves again.  The drive's power is the work rate of its
wrench on the driven part; with ``ideal`` it equals the rate of change of the machine's
energy, which ``tests/test_loads.py`` checks by its own path.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from geomgen.joints.model import FRAME, reach
from geomgen.loads.links import Link
from geomgen.loads.mass import NOT_MACHINE, MassProps, mass_props
from geomgen.loads.motion import Kinematics, kinematics, local_point
from geomgen.loads.solver import Load, Solution, body_of, required, solve, system
from geomgen.mechanisms.assembly import Assembly
from geomgen.params.errors import ParamError
from geomgen.strength.materials import materials as table


@dataclass(frozen=True)
class LoadModel:
    """What a mechanism declares of its load paths at the frames of ``kin``.

    Attributes:
        links: every joint, mesh, contact and drive between its bodies.
        loads: known loads: its springs (internal) and its external loads (``Load.external``).
        drive: the name of the input link (the one ``metrics.drive`` reports).
        drive_part: the part it drives, and ``axis``: in words, its axis or line.
        unit: ``"torque"`` (N m, a rotary drive) or ``"force"`` (N, a cylinder).
        notes: assumptions the report lists.
        gears: each gear's part -> its ``GearSpec`` (the tooth form it is cut with).
        elements: its struts, chain, cylinders and printed supports (``loads.elements``).
        not_checked: loaded elements no strength row covers, in words.
    """

    links: list[Link]
    loads: list[Load]
    drive: str
    drive_part: str
    axis: str
    unit: str
    notes: tuple[str, ...] = ()
    gears: dict = field(default_factory=dict)
    elements: tuple = ()
    not_checked: tuple[str, ...] = ()


ModelFn = Callable[[Assembly, object, Kinematics, bool], LoadModel]


@dataclass(frozen=True)
class LoadResult:
    """The solved loads.

    Attributes:
        kin: the frames' kinematics.
        props: each massive part's mass properties.
        model: the load model solved.
        wrench: each link's wrench on its ``b`` (n, 3), in ``model.links``' order.
        power: each link's work rate on the machine (n,), W: the drives' is what they put in,
            friction's is in the loads.
        residual: the worst relative residual of the bodies' equations.
        ideal: whether friction and external loads were left out.
        loads: the known loads solved with (springs, external, friction, meshes' radial).
        need: each massive part's required (force (n, 2) N, moment about the origin (n,) N m).
        body: each part's body (``solver.body_of``).
    """

    kin: Kinematics
    props: dict[str, MassProps]
    model: LoadModel
    wrench: list[np.ndarray]
    power: list[np.ndarray]
    residual: float
    ideal: bool
    loads: list[Load] = field(default_factory=list)
    need: dict = field(default_factory=dict)
    body: dict = field(default_factory=dict)

    def link(self, name: str) -> list[int]:
        """Indices of the links called ``name``."""
        return [i for i, ln in enumerate(self.model.links) if ln.name == name]

    @property
    def drive_power(self) -> np.ndarray:
        """(n,) W: the power every drive puts in, summed."""
        return sum((self.power[i] for i, ln in enumerate(self.model.links) if ln.drive),
                   np.zeros(len(self.kin.phases_deg)))


def machine_parts(assembly: Assembly, kin: Kinematics) -> list[str]:
    """The parts whose mass the loads carry: joined to the frame, placed by the motion, not the
    field's (plugs, blocks, the tray) and not a spring (its few grams ride on its pins)."""
    joined = reach(assembly.joints)
    return [p.name for p in assembly.parts
            if p.name in joined and kin.has(p.name) and p.kind not in NOT_MACHINE and p.kind != "spring"]


def part_props(assembly: Assembly, materials: dict[str, str]) -> dict[str, MassProps]:
    """Every part's mass properties (all parts, for ``parts[].mass_kg``); the field's are zero.

    Raises:
        ParamError: a part family's material has no density in the materials table.
    """
    out = {}
    for p in assembly.parts:
        if p.kind in NOT_MACHINE:
            out[p.name] = MassProps(0.0, (0.0, 0.0, 0.0), 0.0, 0.0, "the field's, not the machine's")
            continue
        try:
            out[p.name] = mass_props(p, materials.get(p.kind, "steel"))
        except ValueError as exc:
            raise ParamError(f"{exc}: the loads need each part's density", key=f"manufacturing.materials.{p.kind}",
                             allowed=", ".join(m.keys for m in table())) from None
    return out


def twist(kin: Kinematics, part: str, point: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(velocity (n, 2) m/s, angular velocity (n,) rad/s) of the material point of ``part`` at
    ``point`` (n, 2) m; zero for the frame."""
    n = len(point)
    if part == FRAME:
        return np.zeros((n, 2)), np.zeros(n)
    local = local_point(kin.poses[1][part], point * 1e3)
    return kin.velocity(part, local), kin.angle(part)[1]


def link_power(kin: Kinematics, ln: Link, w: np.ndarray) -> np.ndarray:
    """(n,) W: the work rate of wrench ``w`` (on ``b``, reaction on ``a``) in their relative motion."""
    vb, wb = twist(kin, ln.b, ln.point)
    va, wa = twist(kin, ln.a, ln.point)
    return np.einsum("ni,ni->n", w[:, :2], vb - va) + w[:, 2] * (wb - wa)


def _secondary(kin: Kinematics, links: list[Link], sol: Solution, ideal: bool) -> list[Load]:
    """The meshes' radial forces and, unless ideal, every link's friction, from a solution."""
    out: list[Load] = []
    for ln, w in zip(links, sol.wrench):
        if ln.kind == "mesh" and ln.radial is not None:
            fr = np.linalg.norm(w[:, :2], axis=1)[:, None] * ln.tan_alpha * ln.radial   # pushes b off a
            out += _pair(ln, fr, np.zeros(len(fr)), "radial force")
        if ideal or ln.friction is None:
            continue
        vb, wb = twist(kin, ln.b, ln.point)
        va, wa = twist(kin, ln.a, ln.point)
        f = np.linalg.norm(w[:, :2], axis=1)
        if ln.friction.radius_m > 0:                            # a pin or bearing: a moment
            m = -np.sign(wb - wa) * ln.friction.mu * f * ln.friction.radius_m
            out += _pair(ln, np.zeros((len(f), 2)), m, "friction")
        else:                                                   # a slide: along the slide
            v = vb - va
            speed = np.linalg.norm(v, axis=1)
            u = np.where(speed[:, None] > 1e-9, v / np.where(speed > 0, speed, 1.0)[:, None], 0.0)
            out += _pair(ln, -ln.friction.mu * f[:, None] * u, np.zeros(len(f)), "friction")
    return out


def _pair(ln: Link, force: np.ndarray, moment: np.ndarray, what: str) -> list[Load]:
    loads = []
    for part, sign in ((ln.b, 1.0), (ln.a, -1.0)):
        if part != FRAME:
            loads.append(Load(f"{ln.name}: {what}", part, sign * force, ln.point, sign * moment))
    return loads


def analyse(assembly: Assembly, params: object, model_fn: ModelFn, materials: dict[str, str], *,
            ideal: bool, frames: int = 181) -> LoadResult:
    """Solve the mechanism's loads over one cycle at ``frames`` phases (see the module)."""
    period = float(assembly.metrics.get("cycle_period_s", 1.0))
    kin = kinematics(assembly.motion, assembly.cycle_deg, period, frames)
    every = part_props(assembly, materials)
    moving = machine_parts(assembly, kin)
    props = {p: every[p] for p in moving}
    body = body_of(moving, assembly.joints)
    need = required(kin, props)
    model = model_fn(assembly, params, kin, ideal)
    known = [ld for ld in model.loads if not (ideal and ld.external)]
    for ln in model.links:
        for x in (ln.a, ln.b):
            if x != FRAME and x not in body:
                body[x] = FRAME if not kin.has(x) else x
    eq = system(model.links, body, need)
    first = solve(model.links, body, need, known, equations=eq)
    extra = _secondary(kin, model.links, first, ideal)
    sol = solve(model.links, body, need, known + extra, equations=eq)
    if not ideal:                                   # friction from the loads with friction
        extra = _secondary(kin, model.links, sol, ideal)
        sol = solve(model.links, body, need, known + extra, equations=eq)
    power = [link_power(kin, ln, w) for ln, w in zip(model.links, sol.wrench)]
    return LoadResult(kin, every, model, sol.wrench, power, sol.residual, ideal, known + extra, need, body)
