"""The assembly as glTF 2.0 binary (GLB) with node keyframes, for the report's 3D view.

One node per part under a root node that scales millimetres to metres; each part node has
its mesh (positions and indices; no normals, so viewers shade it flat) and a material in the
part's USD colour (red when it collides).  The animation has, per moving part, a translation
and a rotation channel at the same phases as the USD time codes (key i at
``i * period / (k - 1)`` s), and a STEP scale channel (1 or 0) for a part that exists only
in a window of the cycle.  Built in memory with pygltflib.
"""

from __future__ import annotations

import numpy as np
import pygltflib as gl

from geomgen.mechanisms.assembly import Assembly

FLOAT, UINT = 5126, 5125


class _Buffer:
    """The one binary buffer and its views and accessors, appended to as data is added."""

    def __init__(self, doc: gl.GLTF2) -> None:
        self.doc = doc
        self.data = bytearray()

    def add(self, array: np.ndarray, kind: str, *, target: int | None = None, bounds: bool = False) -> int:
        """Append (n, m) float32 or (n,) uint32 data; returns its accessor index."""
        while len(self.data) % 4:
            self.data.append(0)
        blob = np.ascontiguousarray(array).tobytes()
        self.doc.bufferViews.append(gl.BufferView(buffer=0, byteOffset=len(self.data), byteLength=len(blob),
                                                  target=target))
        self.data += blob
        comp = UINT if array.dtype == np.uint32 else FLOAT
        acc = gl.Accessor(bufferView=len(self.doc.bufferViews) - 1, componentType=comp, count=len(array), type=kind)
        if bounds:
            flat = array.reshape(len(array), -1)
            acc.min = [float(x) for x in flat.min(axis=0)]
            acc.max = [float(x) for x in flat.max(axis=0)]
        self.doc.accessors.append(acc)
        return len(self.doc.accessors) - 1


def quaternions_z(deg: np.ndarray) -> np.ndarray:
    """(n, 4) float32 quaternions x, y, z, w of turns ``deg`` (n,) about +z."""
    half = np.radians(np.asarray(deg, dtype=float)) / 2.0
    q = np.zeros((len(half), 4))
    q[:, 2], q[:, 3] = np.sin(half), np.cos(half)
    return q.astype(np.float32)


def visible(phases_deg: np.ndarray, window: tuple[float, float] | None) -> np.ndarray:
    """(k,) bool: a part with ``window`` [start, end) deg exists at each phase (None: always)."""
    if window is None:
        return np.ones(len(phases_deg), dtype=bool)
    return (phases_deg >= window[0]) & (phases_deg < window[1])


def glb_bytes(assembly: Assembly, *, phases_deg: np.ndarray, period_s: float,
              colliding: dict[str, tuple[float, float, float]] | None = None,
              windows: dict[str, tuple[float, float]] | None = None) -> bytes:
    """The GLB of ``assembly`` animated over ``phases_deg`` (k,) deg, one cycle in ``period_s`` s.

    Args:
        assembly: the mechanism.
        phases_deg: the sampled phases, as the USD's time codes.
        period_s: the cycle's duration.
        colliding: colour of each part in a colliding pair.
        windows: [start, end) deg of each part that exists only then.
    """
    colliding, windows = colliding or {}, windows or {}
    doc = gl.GLTF2(asset=gl.Asset(version="2.0", generator="geomgen"), scene=0)
    buf = _Buffer(doc)
    ph = np.asarray(phases_deg, dtype=float)
    poses = assembly.motion(ph)
    times = buf.add((np.arange(len(ph)) * period_s / max(len(ph) - 1, 1)).astype(np.float32), "SCALAR",
                    bounds=True)
    root = gl.Node(name=assembly.mechanism, scale=[0.001, 0.001, 0.001], children=[])
    doc.nodes.append(root)
    anim = gl.Animation(name="cycle", channels=[], samplers=[])
    for part in assembly.parts:
        color = colliding.get(part.name, part.color)
        doc.materials.append(gl.Material(name=part.name, doubleSided=True, pbrMetallicRoughness=gl.PbrMetallicRoughness(
            baseColorFactor=[float(c) for c in color] + [1.0], metallicFactor=0.1, roughnessFactor=0.7)))
        pos = buf.add(part.vertices.astype(np.float32), "VEC3", target=34962, bounds=True)
        idx = buf.add(part.faces.astype(np.uint32).ravel(), "SCALAR", target=34963)
        doc.meshes.append(gl.Mesh(name=part.name, primitives=[gl.Primitive(
            attributes=gl.Attributes(POSITION=pos), indices=idx, material=len(doc.materials) - 1)]))
        pose = poses[part.name]
        node = gl.Node(name=part.name, mesh=len(doc.meshes) - 1,
                       translation=[float(x) for x in pose.translate[0]],
                       rotation=[float(x) for x in quaternions_z(pose.rotate_z[:1])[0]])
        doc.nodes.append(node)
        n = len(doc.nodes) - 1
        root.children.append(n)
        if len(ph) > 1 and (np.ptp(pose.translate, axis=0).max() > 0 or np.ptp(pose.rotate_z) > 0):
            for path, values, kind in (("translation", pose.translate.astype(np.float32), "VEC3"),
                                       ("rotation", quaternions_z(pose.rotate_z), "VEC4")):
                anim.samplers.append(gl.AnimationSampler(input=times, output=buf.add(values, kind),
                                                         interpolation="LINEAR"))
                anim.channels.append(gl.AnimationChannel(sampler=len(anim.samplers) - 1,
                                                         target=gl.AnimationChannelTarget(node=n, path=path)))
        if pose.stretch is not None:          # a spring: scaled along its axis at every key
            node.scale = [float(pose.stretch[0]), 1.0, 1.0]
            if len(ph) > 1:
                values = np.column_stack([pose.stretch, np.ones(len(ph)), np.ones(len(ph))]).astype(np.float32)
                anim.samplers.append(gl.AnimationSampler(input=times, output=buf.add(values, "VEC3"),
                                                         interpolation="LINEAR"))
                anim.channels.append(gl.AnimationChannel(sampler=len(anim.samplers) - 1,
                                                         target=gl.AnimationChannelTarget(node=n, path="scale")))
        if part.name in windows and len(ph) > 1:
            shown = visible(ph, windows[part.name]).astype(np.float32)
            anim.samplers.append(gl.AnimationSampler(input=times, output=buf.add(
                np.repeat(shown[:, None], 3, axis=1), "VEC3"), interpolation="STEP"))
            anim.channels.append(gl.AnimationChannel(sampler=len(anim.samplers) - 1,
                                                     target=gl.AnimationChannelTarget(node=n, path="scale")))
            node.scale = [float(shown[0])] * 3
    doc.scenes.append(gl.Scene(nodes=[0]))
    if anim.channels:
        doc.animations.append(anim)
    doc.buffers.append(gl.Buffer(byteLength=len(buf.data)))
    doc.set_binary_blob(bytes(buf.data))
    return b"".join(doc.save_to_bytes())
