"""Workshop files: print-ready STLs, nested sheet DXFs, bom.csv and the STEP assembly."""

from __future__ import annotations

import csv
import io
from pathlib import Path

import trimesh

from geomgen.export.dxf import write_sheet_dxf
from geomgen.export.oserrors import write_bytes, write_text
from geomgen.export.stl import check_mesh
from geomgen.manufacturing.bom import COLUMNS
from geomgen.manufacturing.plan import Workshop
from geomgen.mechanisms.assembly import Assembly
from geomgen.parts.shape import Shape, pieces


def write_print_stls(workshop: Workshop, folder: Path) -> dict[str, list[str]]:
    """Write each printed part's pieces, on the bed, as binary STL; part -> relative paths."""
    written: dict[str, list[str]] = {}
    for r in workshop.routes:
        if r.printed is None or r.part not in workshop.print_files:
            continue
        (folder / "print").mkdir(exist_ok=True)
        for piece, rel in zip(r.printed.pieces, workshop.print_files[r.part]):
            check_mesh(piece.mesh, rel)
            write_bytes(folder / rel, trimesh.exchange.stl.export_stl(piece.mesh))
            written.setdefault(r.part, []).append(rel)
    return written


def write_sheets(assembly: Assembly, workshop: Workshop, folder: Path, *, kerf: float, tol: float) -> None:
    """Write one DXF per nested sheet (same dialect as the part DXFs)."""
    for s in workshop.sheets:
        (folder / "sheets").mkdir(exist_ok=True)
        placed = []
        for pl in s.sheet.placements:
            profile = assembly.part(pl.part).profile
            assert profile is not None
            placed.append((profile, pl.rotation_deg, pl.offset))
        write_sheet_dxf(placed, folder / s.path, kerf=kerf, tol=tol)


def write_bom_csv(rows: list[dict], path: Path) -> None:
    """The bill of materials as CSV (comma-separated, one header row, lists joined by spaces)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(COLUMNS)
    for row in rows:
        w.writerow([" ".join(row[c]) if isinstance(row[c], list) else row[c] for c in COLUMNS])
    write_text(path, buf.getvalue())


STEP_PROCESSES = ("laser", "print", "stock", "bought")
"""The routes whose parts the STEP holds: what is made, and the bought elements as envelopes."""


def step_solids(assembly: Assembly, workshop: Workshop) -> list[tuple[str, Shape]]:
    """(name, exact shape) of each solid of a made or bought part (laser, print, stock, bought
    with a shape), in the assembly's order; a part of several pieces (a set of screws) gives one
    solid per piece, named ``part#k``; a bought one carries its designation in brackets."""
    out: list[tuple[str, Shape]] = []
    for r in workshop.routes:
        shape = assembly.part(r.part).shape
        if r.process not in STEP_PROCESSES or shape is None:
            continue
        parts = pieces(shape)
        tag = f" [{r.catalogue}]" if r.catalogue else ""
        for k, piece in enumerate(parts, start=1):
            out.append((f"{r.part}#{k}{tag}" if len(parts) > 1 else f"{r.part}{tag}", piece))
    return out


def solid_part(name: str) -> str:
    """The part a STEP solid's name belongs to: ``arm1/arm_screws#2 [ISO 4762 M4x12]`` -> ``arm1/arm_screws``."""
    return name.split(" [", 1)[0].split("#", 1)[0]


def write_assembly_step(assembly: Assembly, solids: list[tuple[str, Shape]], path: Path) -> list[dict]:
    """Write ``assembly.step``; returns ``{name, volume_mm3}`` of each solid (of the part's mesh, mm^3)."""
    from geomgen.export.step import write_step     # OpenCascade takes ~1 s to import: only when needed
    placements = assembly.placements
    write_step([(name, shape, placements[solid_part(name)]) for name, shape in solids], path)
    count: dict[str, int] = {}
    for name, _ in solids:
        count[solid_part(name)] = count.get(solid_part(name), 0) + 1
    # identical pieces share the part's volume
    return [{"name": name, "part": solid_part(name),
             "volume_mm3": assembly.part(solid_part(name)).volume / count[solid_part(name)]} for name, _ in solids]
