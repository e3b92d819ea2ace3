"""The workshop plan of a mechanism: routes, print pieces, nested sheets, and their file names.

Pure: the exporters write what this plans (``geomgen.export.workshop``).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, replace
from typing import Any, Callable

from geomgen.manufacturing.nesting import NestItem, Sheet, nest
from geomgen.manufacturing.routes import Route, route_parts
from geomgen.mechanisms.assembly import Assembly
from geomgen.params import Params
from geomgen.profiles.contour import profile_area


@dataclass(frozen=True)
class NestedSheet:
    """One sheet to cut: its material and thickness (mm), the nest, and its file."""

    material: str
    thickness_mm: float
    sheet: Sheet
    path: str


@dataclass(frozen=True)
class Workshop:
    """Routes of every part (the assembly's order), print files per part, and the sheets."""

    routes: tuple[Route, ...]
    print_files: dict[str, tuple[str, ...]]
    sheets: tuple[NestedSheet, ...]


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9]+", "-", text).strip("-").lower() or "material"


def print_file_names(stem: str, pieces: int) -> tuple[str, ...]:
    """``print/<stem>.stl``, or ``print/<stem>.<i>of<n>.stl`` for a part printed in pieces."""
    if pieces == 1:
        return (f"print/{stem}.stl",)
    return tuple(f"print/{stem}.{i}of{pieces}.stl" for i in range(1, pieces + 1))


def laser_groups(assembly: Assembly, routes: tuple[Route, ...]) -> dict[tuple[str, float], list[NestItem]]:
    """The laser parts by (material, thickness), identical outlines as one item with several parts."""
    groups: dict[tuple[str, float], dict[int, NestItem]] = {}
    for r in routes:
        if r.process == "laser" and r.outline is not None and r.thickness_mm is not None:
            part = assembly.part(r.part)
            same = groups.setdefault((r.material, r.thickness_mm), {})
            item = same.get(id(part.profile))
            same[id(part.profile)] = replace(item, parts=(*item.parts, r.part)) if item is not None else \
                NestItem(r.part, r.outline, (r.part,), _area(assembly, r.part))
    return {key: list(same.values()) for key, same in groups.items()}


def plan_workshop(assembly: Assembly, params: Params, *, safe_name: Callable[[str], str],
                  nest_sheets: bool = True) -> Workshop:
    """Route every part, and nest the laser parts on sheets.

    Args:
        assembly: the built mechanism.
        params: its parameters (``manufacturing`` and ``output`` tables).
        safe_name: part name -> file stem.
        nest_sheets: False to skip the nesting (``check``: no files are written).

    Raises:
        ParamError: bad ``[manufacturing]`` settings (see ``route_parts``).
    """
    mf, out = params.manufacturing, params.output
    routes = tuple(route_parts(assembly, mf, kerf=out.kerf, tol=out.tolerance))
    print_files = {r.part: print_file_names(safe_name(r.part), len(r.printed.pieces))
                   for r in routes if r.process == "print" and r.printed is not None}
    sheets: list[NestedSheet] = []
    if nest_sheets:
        for (material, thickness), items in laser_groups(assembly, routes).items():
            nested = nest(items, mf.sheet, mf.nesting_gap, evaluations=mf.nesting_evaluations)
            for k, sheet in enumerate(nested, start=1):
                path = f"sheets/{_slug(material)}_{thickness:g}mm_{k}.dxf"
                sheets.append(NestedSheet(material, thickness, sheet, path))
    return Workshop(routes, print_files, tuple(sheets))


def _area(assembly: Assembly, part: str) -> float:
    profile = assembly.part(part).profile
    assert profile is not None, part
    return profile_area(profile)


def manufacturing_section(workshop: Workshop, params: Params, files_of: dict[str, list[str]], *,
                          bom: list[dict], step_solids: list[dict]) -> dict:
    """The ``manufacturing`` block of report.json.

    Args:
        workshop: the plan.
        params: the parameters (bed, sheet, gap).
        files_of: part name -> the files it is made from (relative to the report folder).
        bom: the bill of materials rows.
        step_solids: ``{name, volume_mm3}`` of each solid in ``assembly.step`` (empty if none was written).
    """
    mf = params.manufacturing
    parts = []
    for r in workshop.routes:
        row: dict[str, Any] = {"part": r.part, "process": r.process, "material": r.material,
                               "thickness_mm": r.thickness_mm,
               "quantity": r.quantity, "files": files_of.get(r.part, [])}
        if r.stock:
            row["stock"] = [{"item": s.item, "cut_length_mm": s.length_mm, "drilling": list(s.drilling)}
                            for s in r.stock]
        if r.catalogue:
            row["catalogue"] = r.catalogue
        if r.printed is not None:
            row["print_pieces_mm"] = [list(p.size_mm) for p in r.printed.pieces]
            row["on_largest_flat_face"] = all(p.on_largest_face for p in r.printed.pieces)
        if not r.fits:
            row["fits"] = False
        if r.note:
            row["note"] = r.note
        parts.append(row)
    sheets = [{"path": s.path, "material": s.material, "thickness_mm": s.thickness_mm,
               "size_mm": list(s.sheet.size_mm), "utilisation": s.sheet.utilisation,
               "used_mm": list(s.sheet.used_mm),
               "parts": [p.part for p in s.sheet.placements]} for s in workshop.sheets]
    return {"printer_bed_mm": list(mf.printer_bed), "sheet_mm": list(mf.sheet), "nesting_gap_mm": mf.nesting_gap,
            "nesting_evaluations": mf.nesting_evaluations, "parts": parts, "sheets": sheets, "bom": bom,
            "step_solids": step_solids}


def unrouted_warnings(workshop: Workshop) -> list[str]:
    """One warning per part that no route takes, naming it and saying why."""
    return [f"{r.part}: no route makes it: {r.note}" for r in workshop.routes if not r.fits]
