"""The bill of materials: what to cut, print, saw from stock and buy, with quantities and files.

Pure: rows of plain values; ``geomgen.export.workshop`` writes them as CSV and the report shows them.
"""

from __future__ import annotations

import os
import re

import numpy as np

from geomgen.manufacturing.plan import Workshop
from geomgen.manufacturing.printing import ALIGN_PIN_D, ALIGN_PIN_DEPTH
from geomgen.manufacturing.routes import DEFAULT_MATERIALS, OUTLINE_TOL
from geomgen.profiles.contour import discretize
from geomgen.mechanisms.assembly import Assembly

COLUMNS = ("item", "process", "material", "size", "quantity", "files", "parts")


def _item_name(part: str) -> str:
    """``left/planet_gear_3`` -> ``planet_gear``; ``arm2/cam`` -> ``cam``."""
    return re.sub(r"_\d+$", "", part.split("/")[-1])


def _size(values) -> str:
    return " x ".join(f"{v:.1f}" for v in values)


def bom_rows(assembly: Assembly, workshop: Workshop, files_of: dict[str, list[str]], *,
             stock_material: str = DEFAULT_MATERIALS["pin"]) -> list[dict]:
    """One row per distinct item, in the parts' order: laser and printed parts, stock cuts, bought items.

    Identical parts (same process, material and geometry) share a row; ``quantity`` counts them.
    Pins and other stock fitted into a made part are of ``stock_material``.
    """
    rows: dict[tuple, dict] = {}

    def add(key: tuple, item: str, process: str, material: str, size: str, part: str, files: list[str],
            count: int = 1) -> None:
        row = rows.setdefault(key, {"item": item, "process": process, "material": material, "size": size,
                                    "quantity": 0, "files": [], "parts": []})
        row["quantity"] += count
        row["files"] += [f for f in files if f not in row["files"]]
        if part not in row["parts"]:
            row["parts"].append(part)

    dowels = 0
    key: tuple
    for r in workshop.routes:
        part = assembly.part(r.part)
        files = files_of.get(r.part, [])
        if r.process == "laser":
            assert part.profile is not None
            ext = np.ptp(discretize(part.profile.outer, OUTLINE_TOL), axis=0)
            size = f"{r.thickness_mm:g} mm sheet, {_size(ext)} mm"
            process = "laser"
            if part.profile.sheet_metal:          # a flat pattern: cut, then formed
                process = "sheet metal: laser, then bend/roll (" + "; ".join(part.profile.forming()) + ")"
                size += " flat"
            key = ("laser", r.material, r.thickness_mm, round(part.volume, 1), tuple(np.round(np.sort(ext), 2)))
            add(key, _item_name(r.part), process, r.material, size, r.part, files)
        elif r.process == "print" and r.printed is not None:
            sizes = [p.size_mm for p in r.printed.pieces]
            size = "; ".join(_size(s) for s in sizes) + " mm"
            if len(sizes) > 1:
                size = f"{len(sizes)} segments: {size}"
            key = ("print", r.material, round(part.volume, 1), tuple(tuple(round(v, 2) for v in s) for s in sizes))
            add(key, _item_name(r.part), "print", r.material, size, r.part, files)
            dowels += r.printed.dowels
        elif r.process == "bought":
            add(("bought", r.catalogue), r.catalogue, "bought", "", "", r.part, files, count=part.count)
        elif not r.fits:
            add(("unrouted", r.part), _item_name(r.part), r.process, r.material, "does not fit: " + r.note, r.part, [])
        for cut in r.stock:
            size = f"cut {cut.length_mm:.1f} mm" + ("; " + "; ".join(cut.drilling) if cut.drilling else "")
            material = r.material if r.process == "stock" else stock_material
            add(("stock", cut.item, round(cut.length_mm, 2), cut.drilling), cut.item, "stock", material, size,
                r.part, [])
    for part in assembly.parts:                # holes reamed or tapped after cutting
        if part.profile is not None and part.dxf:
            for c in part.profile.circles:
                if c.note:
                    add(("machining", c.note), c.note, "machining", "", f"hole {2 * c.r:g} mm as cut", part.name, [])
    for st in assembly.stacks:                 # the retaining rings on the shafts
        for it in st.items:
            if it.ring:
                add(("bought", it.ring), it.ring, "bought", "", "", st.shaft, [])
    if dowels:
        length = 2.0 * ALIGN_PIN_DEPTH
        add(("stock", "dowel"), f"steel dowel D{ALIGN_PIN_D:g}", "stock", "steel",
            f"{length:g} mm long, joins printed segments", "", [], count=dowels)
        rows[("stock", "dowel")]["parts"] = [r.part for r in workshop.routes if r.printed and r.printed.dowels]
    for row in rows.values():
        if row["process"] in ("laser", "print") and len(row["parts"]) > 1:
            common = os.path.commonprefix([_item_name(p) for p in row["parts"]]).rstrip("_-")
            names = list(dict.fromkeys(_item_name(p) for p in row["parts"]))
            row["item"] = common or " / ".join(names)
    return list(rows.values())
