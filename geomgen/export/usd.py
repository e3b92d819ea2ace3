"""The USD assembly stage: one Xform per part holding its Mesh and a display colour.

Stage unit mm (metersPerUnit 0.001), up axis Y (the machine frame's y is up).
Each part's placement is a translate op followed by a rotateZ op, never a
matrix, so that the animation interpolates rigidly; time code i is the i-th
sampled phase of one cycle, and the time codes per second make it play in real time.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
from pxr import Gf, Tf, Usd, UsdGeom, UsdValidation, Vt

from geomgen.export.gltf import visible
from geomgen.export.oserrors import from_message, quiet

from geomgen.mechanisms.assembly import Assembly
from geomgen.parts.solid import Part

_PRIM_NAME = re.compile(r"[^A-Za-z0-9_]")

METERS_PER_UNIT = 0.001
"""The stage's unit is the millimetre, as in every geomgen file."""


def prim_path(root: str, part_name: str) -> str:
    """USD prim path of a part: ``/root/arm1/back_duckbill`` for ``arm1/back_duckbill``."""
    segs = []
    for seg in part_name.split("/"):
        seg = _PRIM_NAME.sub("_", seg)
        segs.append(seg if seg and not seg[0].isdigit() else "_" + seg)
    return "/" + "/".join([root, *segs])


def build_stage(assembly: Assembly, path: Path, *, phases_deg: np.ndarray | None = None,
                period_s: float = 1.0, colliding: dict[str, tuple[float, float, float]] | None = None,
                markers: list[dict] | None = None,
                windows: dict[str, tuple[float, float]] | None = None) -> Usd.Stage:
    """Create the stage for ``assembly`` at ``path`` (not yet saved).

    Args:
        assembly: the mechanism.
        path: the stage's file.
        phases_deg: (k,) phases of one cycle to animate, time code i at phases_deg[i];
            None gives a still stage at phase 0.
        period_s: the cycle's duration, so the animation plays in real time.
        colliding: display colour for parts in a colliding pair, by part name.
        markers: ``{"name", "point" (3,), "phase_deg", "index"}``: a red sphere shown at
            the time code ``index`` where a pair collides worst.
        windows: [start, end) deg of each part that exists only then: its ``visibility`` is
            time-sampled, invisible at the time codes outside the window.
    """
    stage = Usd.Stage.CreateNew(str(path))
    UsdGeom.SetStageMetersPerUnit(stage, METERS_PER_UNIT)
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.y)
    root = UsdGeom.Xform.Define(stage, "/" + assembly.mechanism)
    stage.SetDefaultPrim(root.GetPrim())
    animated = phases_deg is not None and len(phases_deg) > 1
    ph = np.asarray(phases_deg if animated else [0.0], dtype=float)
    poses = assembly.motion(ph)
    if animated:
        stage.SetStartTimeCode(0)
        stage.SetEndTimeCode(len(ph) - 1)
        stage.SetTimeCodesPerSecond((len(ph) - 1) / period_s)
    colliding = colliding or {}
    for part in assembly.parts:
        ppath = prim_path(assembly.mechanism, part.name)
        for parent in _parents(ppath):
            if not stage.GetPrimAtPath(parent):
                UsdGeom.Xform.Define(stage, parent)
        xf = UsdGeom.Xform.Define(stage, ppath)
        pose = poses[part.name]
        t_op, r_op = xf.AddTranslateOp(), xf.AddRotateZOp()
        if pose.stretch is not None:             # a spring: scaled along its axis, then placed
            s_op = xf.AddScaleOp()
            for i in range(len(ph) if animated else 1):
                s_op.Set(Gf.Vec3f(float(pose.stretch[i]), 1.0, 1.0), Usd.TimeCode(i) if animated else
                         Usd.TimeCode.Default())
        moves = animated and (np.ptp(pose.translate, axis=0).max() > 0 or np.ptp(pose.rotate_z) > 0)
        if moves:
            for i in range(len(ph)):
                t_op.Set(Gf.Vec3d(*map(float, pose.translate[i])), Usd.TimeCode(i))
                r_op.Set(float(pose.rotate_z[i]), Usd.TimeCode(i))
        else:
            t_op.Set(Gf.Vec3d(*map(float, pose.translate[0])))
            r_op.Set(float(pose.rotate_z[0]))
        mesh = _define_mesh(stage, ppath, part, colliding.get(part.name, part.color))
        if animated and windows and part.name in windows:
            vis = xf.CreateVisibilityAttr()
            for i, shown in enumerate(visible(ph, windows[part.name])):
                vis.Set(UsdGeom.Tokens.inherited if shown else UsdGeom.Tokens.invisible, Usd.TimeCode(i))
        if part.name in colliding:
            mesh.GetPrim().SetCustomDataByKey("geomgen:collides", True)
    if markers:
        _add_markers(stage, assembly.mechanism, markers, len(ph) if animated else 0)
    return stage


def _define_mesh(stage: Usd.Stage, ppath: str, part: Part, color: tuple[float, float, float]) -> UsdGeom.Mesh:
    """The part's Mesh under its Xform at ``ppath``: flat-shaded triangles, extent, display colour."""
    # named after the part, so importers that fold the Xform into one object keep the name
    mesh = UsdGeom.Mesh.Define(stage, f"{ppath}/{ppath.rsplit('/', 1)[1]}_mesh")
    pts = np.ascontiguousarray(part.vertices, dtype=np.float32)
    mesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(pts))
    mesh.CreateFaceVertexCountsAttr(Vt.IntArray.FromNumpy(np.full(len(part.faces), 3, dtype=np.int32)))
    mesh.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(
        np.ascontiguousarray(part.faces.ravel(), dtype=np.int32)))
    mesh.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)
    # flat faces: face-varying normals, so viewers do not smooth across sharp edges
    mesh.CreateNormalsAttr(Vt.Vec3fArray.FromNumpy(np.repeat(_face_normals(pts, part.faces), 3, axis=0)))
    mesh.SetNormalsInterpolation(UsdGeom.Tokens.faceVarying)
    mesh.CreateOrientationAttr(UsdGeom.Tokens.rightHanded)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    mesh.CreateExtentAttr(Vt.Vec3fArray([Gf.Vec3f(*map(float, lo)), Gf.Vec3f(*map(float, hi))]))
    mesh.CreateDisplayColorAttr(Vt.Vec3fArray([Gf.Vec3f(*color)]))
    mesh.GetPrim().SetCustomDataByKey("geomgen:part", part.name)
    return mesh


def _add_markers(stage: Usd.Stage, mechanism: str, markers: list[dict], frames: int) -> None:
    """A red sphere per marker under ``/<mechanism>/collisions``, shown only at its time code
    when the stage is animated over ``frames`` time codes (0: a still stage)."""
    UsdGeom.Scope.Define(stage, f"/{mechanism}/collisions")
    for k, mk in enumerate(markers, start=1):
        sphere = UsdGeom.Sphere.Define(stage, f"/{mechanism}/collisions/collision_{k}")
        sphere.CreateRadiusAttr(6.0)
        sphere.CreateExtentAttr(Vt.Vec3fArray([Gf.Vec3f(-6, -6, -6), Gf.Vec3f(6, 6, 6)]))
        sphere.AddTranslateOp().Set(Gf.Vec3d(*map(float, mk["point"])))
        sphere.CreateDisplayColorAttr(Vt.Vec3fArray([Gf.Vec3f(1.0, 0.0, 0.0)]))
        prim = sphere.GetPrim()
        prim.SetCustomDataByKey("geomgen:pair", mk["name"])
        prim.SetCustomDataByKey("geomgen:phase_deg", float(mk["phase_deg"]))
        if frames:
            vis = sphere.CreateVisibilityAttr()
            i = int(mk["index"])
            for t in sorted({0, max(i - 1, 0), i, min(i + 1, frames - 1), frames - 1}):
                vis.Set(UsdGeom.Tokens.inherited if t == i else UsdGeom.Tokens.invisible, Usd.TimeCode(t))


def _face_normals(pts: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Unit normals (k, 3) float32 of counter-clockwise triangles."""
    tri = pts[faces].astype(np.float64)
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    return np.ascontiguousarray(n, dtype=np.float32)


def _parents(path: str) -> list[str]:
    segs = path.strip("/").split("/")
    return ["/" + "/".join(segs[:i]) for i in range(2, len(segs))]


def validation_errors(stage: Usd.Stage) -> list[str]:
    """Errors from every registered ``pxr.UsdValidation`` validator (warnings are left out)."""
    registry = UsdValidation.ValidationRegistry()
    ctx = UsdValidation.ValidationContext(registry.GetOrLoadAllValidators())
    errors = ctx.Validate(stage)
    return [e.GetMessage() for e in errors
            if e.GetType() == UsdValidation.ValidationErrorType.Error]


def write_usd(assembly: Assembly, path: Path, **options) -> None:
    """Write the assembly stage to ``path`` (``.usda``), validated; ``options`` as build_stage.

    Raises:
        ValueError: a USD validator reports an error.
        OSError: the file could not be written (no space, a read-only file system, no permission).
    """
    try:
        with quiet(2):                 # USD's Tf diagnostics: one line per failed buffer flush
            stage = build_stage(assembly, path, **options)
            errors = validation_errors(stage)
            if not errors:
                stage.GetRootLayer().Save()
    except Tf.ErrorException as exc:
        cause = from_message(str(exc), path)
        if cause is None:
            raise
        raise cause from None
    if errors:
        raise ValueError(f"{path.name}: USD validation errors: {'; '.join(errors[:5])}")
