"""Binary STL, one file per part, checked watertight, consistently wound, positive volume."""

from __future__ import annotations

from pathlib import Path

import trimesh

from geomgen.export.oserrors import write_bytes
from geomgen.parts.solid import Part


def part_mesh(part: Part) -> trimesh.Trimesh:
    """The part as a trimesh mesh, unprocessed so that manifoldness is kept."""
    return trimesh.Trimesh(vertices=part.vertices, faces=part.faces, process=False)


def check_mesh(mesh: trimesh.Trimesh, name: str) -> None:
    """Raise ValueError unless the mesh is watertight, consistently wound and of positive volume."""
    if not mesh.is_watertight:
        raise ValueError(f"{name}: mesh is not watertight")
    if not mesh.is_winding_consistent:
        raise ValueError(f"{name}: mesh winding is not consistent")
    if not mesh.volume > 0:
        raise ValueError(f"{name}: mesh volume is not positive")


def write_stl(part: Part, path: Path) -> None:
    """Write ``part`` to ``path`` as binary STL in mm, after checking the mesh."""
    mesh = part_mesh(part)
    check_mesh(mesh, part.name)
    write_bytes(path, trimesh.exchange.stl.export_stl(mesh))
