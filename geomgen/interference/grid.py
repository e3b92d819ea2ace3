"""The phase grid of a sweep: each part's poses at the fine phases, its FCL body and slab
bounds, the frames motion is bounded in, and the 2D models of pairs, each computed once.

The coarse grid (the user's step) lies inside the fine grid of the walks: coarse phase c
is fine node c * k; fine node i is at phase start + i * h.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Callable

import numpy as np

from geomgen.interference import narrow, planar, planar_walk, revolution, symmetry
from geomgen.interference.bounds import slab_boxes, slab_corners, world_boxes
from geomgen.interference.motion_bound import bounding_circle, chords, segment_bounds
from geomgen.interference.narrow import Body
from geomgen.interference.paths import Motion2D
from geomgen.mechanisms.assembly import Assembly, Poses, pose_matrices
from geomgen.parts.solid import Part

FINE_DEG = 0.01
"""Finest phase step of the walks, deg: collision edges are located to it."""
PROJECTION_FACES = 1_000_000
"""Two parts seen along z get a 2D view only where their face counts multiply to at least
this (FCL is slow on interlocked large meshes, such as two needle manifolds)."""


def _body(part: Part) -> Body:
    boxes, rings = slab_boxes(part.vertices, part.faces)
    return Body(part, narrow.Geometry(part), slab_corners(boxes), rings, narrow.convex_mesh(part),
                bounding_circle(part.vertices))


def make_bodies(assembly: Assembly, names: set[str]) -> dict[str, Body]:
    """One FCL geometry per mesh (parts that share a mesh share it), one object per part."""
    shared: dict[int, Body] = {}
    out = {}
    for p in assembly.parts:
        if p.name in names:
            key = id(p.vertices)
            if key not in shared:
                shared[key] = _body(p)
            out[p.name] = replace(shared[key], part=p, _obj=None)
    return out


@dataclass
class Grid:
    """The coarse grid (the user's step) inside the fine grid of the walk.

    Coarse phase c is fine node c * k; fine node i is at phase start + i * h.
    """

    phases: np.ndarray            # (n,) coarse phases, deg
    k: int                        # fine nodes per coarse step
    h: float                      # fine step, deg
    fine: np.ndarray              # (n * k + 1,) fine phases, deg (the last closes the cycle)
    poses: dict[str, Poses]       # each part's poses at the fine phases
    mats: dict[str, np.ndarray]   # each part's (n, 4, 4) transforms at the coarse phases
    boxes: dict[str, tuple[np.ndarray, np.ndarray]]   # slab world boxes at the coarse phases
    frames: list[Poses]           # fixed and turning-in-place frames to bound motion in
    circles: dict[str, tuple[np.ndarray, float]]      # each part's bounding circle
    _chords: dict[tuple[str, int], np.ndarray] = field(default_factory=dict)
    _prisms: dict[tuple[int, int, float], object] = field(default_factory=dict)
    _models: dict[tuple[int, int, float, float, bool], planar_walk.Model | None] = field(default_factory=dict)
    _still: dict[str, bool] = field(default_factory=dict)
    _turns: dict[str, bytes | None] = field(default_factory=dict)
    _rz: dict[tuple, np.ndarray] = field(default_factory=dict)
    _last_bound: tuple[tuple[str, str], np.ndarray] | None = None

    def _kept(self, key: tuple, build: Callable[..., np.ndarray], *args: object) -> np.ndarray:
        """The image boxes kept under ``key``: ``build(*args)``, once."""
        if key not in self._rz:
            self._rz[key] = build(*args)
        return self._rz[key]

    def model(self, a: Body, b: Body, dz: float, band: float, *, convex: bool = False) -> planar_walk.Model | None:
        """The 2D model of two parts at height offset dz (``planar_walk.Model``): against a
        plate (exact, unless part of the other lies beyond the plate's height: the part
        within ``band`` of its faces then counts, seen along z), else both seen along z (a
        lower bound; two convex parts only if ``convex``); once per pair of meshes, offset and band."""
        whole = self.prism_pair(a, b, dz)
        if whole is not None and whole.rest is None:
            band = 0.0                               # nothing beyond the plate: one model
        key = (id(a.part.vertices), id(b.part.vertices), round(dz, 9), band, convex)
        if key not in self._models:
            pp = whole if whole is None or whole.rest is None else planar.prism_pair(a.part, b.part, dz, band)
            if pp is not None:
                m = planar_walk.model([pp.inside, pp.rest], pp.section, moving_is_a=not pp.swapped,
                                      exact=pp.rest is None, slack=pp.slack)
            elif not convex and (a.convex and b.convex
                                 or len(a.part.faces) * len(b.part.faces) < PROJECTION_FACES):
                m = None          # FCL measures small or convex parts in microseconds: no 2D view
            else:
                outlines = planar.projection_pair(a.part, b.part, dz)
                m = None if outlines is None else planar_walk.model([outlines[0]], outlines[1],
                                                                    moving_is_a=True, exact=False)
            self._models[key] = m
        return self._models[key]

    def revolution_bound(self, a: Body, b: Body, target: float, cell: float) -> float | None:
        """A lower bound (mm) on the distance of parts a and b's surfaces at every phase, where b
        only turns about one axis fixed in both (``revolution``: reaching ``target`` with boxes
        merged ``cell`` mm wide, where it can), else None."""
        pa, pb = self.poses[a.part.name], self.poses[b.part.name]
        axes = revolution.fixed_axis(pa, pb)
        if axes is None:
            return None
        dz = float(pb.translate[0, 2] - pa.translate[0, 2])               # b's z in a's frame
        keys = []
        for body, axis, shift in ((a, axes[0], 0.0), (b, axes[1], dz)):
            key = (id(body.part.vertices), axis.tobytes(), shift)     # exact: no pair's result hangs on another's
            self._kept(key, revolution.rz_boxes, body.part.vertices, body.part.faces, axis, shift)
            keys.append(key)
        full = self._image_bound(keys[0], keys[1], target, cell)
        turn = revolution.turn_range(pa, pb)
        if full >= target or target > revolution.SECTOR_REACH_MM or turn[1] - turn[0] > revolution.MAX_SWING_RAD:
            return full
        # a swing through part of a turn: the arcs keep apart what the whole turn's images cannot
        # (weighed up to past the distance measured, target + its tolerance, so the bound is the arcs')
        swept = [self._kept(("arcs",) + key, revolution.arcs, body.part.vertices, body.part.faces, axis)
                 for key, body, axis in zip(keys, (a, b), axes)]
        return max(full, revolution.sector_distance(self._rz[keys[0]], swept[0], self._rz[keys[1]], swept[1],
                                                    turn, 1.1 * target + 0.02))

    def _image_bound(self, a: tuple, b: tuple, target: float, cell: float) -> float:
        """A lower bound (mm) on the distance of the images kept under keys a and b: their boxes
        merged into cells 8 times a power of two no wider than ``cell`` where that reaches
        ``target`` already, else into cells of that power (each merge kept: pairs share them)."""
        fine = 2.0 ** math.floor(math.log2(cell))

        def boxes(key: tuple, width: float) -> np.ndarray:
            return self._kept(("merged", key, width), revolution.merged, self._rz[key], width)

        coarse = revolution.box_distance(boxes(a, 8.0 * fine), boxes(b, 8.0 * fine))
        if coarse >= target:
            return coarse
        return revolution.box_distance(boxes(a, fine), boxes(b, fine))

    def orbit_bound(self, a: Body, b: Body, target: float, cell: float) -> float | None:
        """A lower bound (mm) on the distance of parts a and b's surfaces at every phase, where
        one keeps still and the other turns about an axis fixed in a frame that turns in place
        (a planet on its carrier, ``revolution.orbit_boxes``), else None."""
        for still, moving in ((a, b), (b, a)):
            ps, pm = self.poses[still.part.name], self.poses[moving.part.name]
            if not self.still(still.part.name) or float(np.ptp(pm.translate[:, 2])) > revolution.AXIS_TOL_MM:
                continue
            for frame in self.frames[1:]:
                axes = revolution.fixed_axis(frame, pm)
                if axes is None:
                    continue
                (cs, sn), t = ps.cos_sin, frame.translate[0, :2] - ps.translate[0, :2]
                centre = np.array([cs[0] * t[0] + sn[0] * t[1], -sn[0] * t[0] + cs[0] * t[1]])   # in still's frame
                dz = float(pm.translate[0, 2] - ps.translate[0, 2])
                R = float(np.hypot(*axes[0]))
                key = (id(still.part.vertices), centre.tobytes(), 0.0)
                self._kept(key, revolution.rz_boxes, still.part.vertices, still.part.faces, centre)
                orbit = ("orbit", id(moving.part.vertices), axes[1].tobytes(), R, dz)
                self._kept(orbit, revolution.orbit_boxes, moving.part.vertices, moving.part.faces, axes[1], R, dz)
                return self._image_bound(key, orbit, target, cell)
        return None

    def motion2d(self, moving: str, fixed: str) -> Motion2D:
        """Part ``moving``'s placement in part ``fixed``'s frame at every fine phase."""
        r = symmetry.relative_motion(self.poses[moving], self.poses[fixed])
        return Motion2D(r[:, 3], r[:, 4], r[:, 0], r[:, 1])

    def prism_pair(self, a: Body, b: Body, dz: float):
        """The 2D set-up of two parts at height offset dz (``planar.prism_pair``), once per
        pair of meshes and offset."""
        key = (id(a.part.vertices), id(b.part.vertices), round(dz, 9))
        if key not in self._prisms:
            self._prisms[key] = planar.prism_pair(a.part, b.part, dz)
        return self._prisms[key]

    def chords(self, name: str, frame: int) -> np.ndarray:
        """(N - 1,) motion bound of part ``name``'s points per fine segment, seen from
        frame ``frame`` (computed once)."""
        key = (name, frame)
        if key not in self._chords:
            self._chords[key] = chords(self.poses[name], self.frames[frame], self.circles[name])
        return self._chords[key]

    def motion_bound(self, a: str, b: str) -> np.ndarray:
        """(N - 1,) bound per fine segment on how much the distance of a and b can shrink (the
        last pair's kept: a pair asks for it from each of its walks)."""
        if self._last_bound is not None and self._last_bound[0] == (a, b):
            return self._last_bound[1]
        frames = tuple((self.chords(a, f), self.chords(b, f)) for f in range(len(self.frames)))
        # seen from a part that never moves is seen from the fixed frame, the first of them
        out = segment_bounds(self.poses[a], self.poses[b], self.circles[a], self.circles[b],
                             frames=frames, direct=(not self.still(b), not self.still(a)))
        out.flags.writeable = False
        self._last_bound = ((a, b), out)
        return out

    def still(self, name: str) -> bool:
        """Whether part ``name`` keeps one pose at every fine phase (computed once)."""
        if name not in self._still:
            p = self.poses[name]
            self._still[name] = bool(np.ptp(p.translate, axis=0).max() <= 0.0 and np.ptp(p.rotate_z) <= 0.0)
        return self._still[name]

    def turning(self, names: tuple[str, ...]) -> list[Poses]:
        """The distinct turns among the parts ``names`` and the frames that turn in place, as
        poses (each kept once, by its turn from its first phase; computed once per part)."""
        out, seen = [], set()
        for key, p in [*((n, self.poses[n]) for n in names), *((f"frame {i}", f) for i, f in enumerate(self.frames))]:
            if key not in self._turns:
                self._turns[key] = (np.round(p.rotate_z - p.rotate_z[0], 9).tobytes()
                                    if np.ptp(p.rotate_z) > 0.0 else None)
            turn = self._turns[key]
            if turn is not None and turn not in seen:
                seen.add(turn)
                out.append(p)
        return out

    def matrix(self, name: str, i: int) -> np.ndarray:
        """4x4 transform of part ``name`` at fine node i."""
        p = self.poses[name]
        if i % self.k == 0 and i // self.k < len(self.phases):
            return self.mats[name][i // self.k]
        return pose_matrices(p.translate[i:i + 1], p.rotate_z[i:i + 1])[0]


def make_grid(assembly: Assembly, names: set[str], phases: np.ndarray, bodies: dict[str, Body]) -> Grid:
    """The grid of ``phases`` (evenly spaced, deg) for the parts ``names``.

    Raises:
        ValueError: the phases are not evenly spaced and increasing.
    """
    if len(phases) > 1:
        step = float(phases[1] - phases[0])
        if step <= 0 or not np.allclose(np.diff(phases), step, rtol=0.0, atol=1e-9 * max(1.0, step)):
            raise ValueError("the sweep needs evenly spaced, increasing phases")
    else:
        step = assembly.cycle_deg
    k = max(1, int(math.ceil(step / FINE_DEG - 1e-9)))
    h = step / k
    fine = phases[0] + h * np.arange(len(phases) * k + 1)
    poses = assembly.motion(fine)
    poses = {n: poses[n] for n in names}
    mats = {n: pose_matrices(poses[n].translate[::k][:len(phases)], poses[n].rotate_z[::k][:len(phases)])
            for n in names}
    boxes = {n: world_boxes(bodies[n].corners, mats[n]) for n in names}
    return Grid(phases, k, h, fine, poses, mats, boxes, _frames(poses, len(fine)),
                 {n: bodies[n].circle for n in names})


MAX_FRAMES = 6
"""Frames, the fixed one included, that motion bounds are taken in."""


def _frames(poses: dict[str, Poses], n: int) -> list[Poses]:
    """The fixed frame and the distinct frames of parts that turn in place (a carrier):
    two parts on a carrier move little against it however fast they move in the machine."""
    out = [Poses(np.zeros((n, 3)), np.zeros(n))]
    seen = {b""}
    for name in sorted(poses):
        p = poses[name]
        if np.ptp(p.translate, axis=0).max() > 1e-9:
            continue
        turn = np.round(p.rotate_z - p.rotate_z[0], 9)
        # a frame turning about a fixed point: the same whatever its angle at phase 0
        key = b"" if not turn.any() else np.round(p.translate[0, :2], 9).tobytes() + turn.tobytes()
        if key not in seen and len(out) < MAX_FRAMES:
            seen.add(key)
            out.append(p)
    return out
