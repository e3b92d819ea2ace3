"""A closed mesh's volume, centre of mass and moment of inertia (per unit density).

Both the spring's sizing (``mechanisms.spring``) and the loads (``loads.mass``) weigh parts by
their meshes; this is the one place that does, kept by the mesh's value, so a part rebuilt from
unchanged inputs (the same bytes, whichever builder made it) is not weighed again.
"""

from __future__ import annotations

import numpy as np
from trimesh import triangles

from geomgen.memo import by_identity, memo


@by_identity(maxsize=512)
def mesh_props(vertices: np.ndarray, faces: np.ndarray) -> tuple[float, tuple[float, float, float], float]:
    """(volume mm^3, centre (x, y, z) mm, I_zz about the centre per unit density mm^5) of the
    closed mesh ``vertices`` (n, 3) mm, ``faces`` (m, 3); zero centre and inertia if it has no
    volume.  The very arrays met again (a part kept by its builder, renamed per arm) are not
    even keyed; equal ones are not weighed again (keying a mesh costs a tenth of weighing it)."""
    return _weighed(vertices, faces)


@memo(maxsize=512)
def _weighed(vertices: np.ndarray, faces: np.ndarray) -> tuple[float, tuple[float, float, float], float]:
    tri = np.asarray(vertices, dtype=np.float64)[faces]          # what trimesh.Trimesh weighs, without one
    mp = triangles.mass_properties(tri, crosses=triangles.cross(tri))
    volume = float(mp.volume)
    centre = np.asarray(mp.center_mass, dtype=float) if volume > 0 else np.zeros(3)
    inertia = mp.inertia
    izz = float(inertia[2, 2]) if volume > 0 and inertia is not None else 0.0
    return volume, (float(centre[0]), float(centre[1]), float(centre[2])), izz
