"""Laser parts nested on sheets with sparrow (spyrrow), seeded and budgeted so runs repeat.

sparrow packs a strip of fixed height and the least width.  A sheet is cut from it:
the parts that lie wholly within the sheet's width make one sheet, and the rest are
nested again, until every part has a place.  Pure: nothing here writes a file.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import spyrrow

ORIENTATIONS = (0.0, 90.0, 180.0, 270.0)
"""Turns a part may take on the sheet, deg (sheet grain aside, any quarter turn is fine)."""
SEED = 0
"""The nester's seed: fixed, so the same parts give the same sheets."""
TIME_LIMIT_S = 600
"""The nester's time limit, s; the evaluation budget ends it long before, so results repeat."""


@dataclass(frozen=True)
class NestItem:
    """Copies of one outline to nest.

    Attributes:
        key: identifies the outline (the first part's name).
        outline: (n, 2) polygon holding the part, counter-clockwise, mm.
        parts: the part names, one per copy.
        area_mm2: the part's own area (its holes taken out), for the sheet's utilisation.
    """

    key: str
    outline: np.ndarray
    parts: tuple[str, ...]
    area_mm2: float


@dataclass(frozen=True)
class Placement:
    """A part on a sheet: turned by ``rotation_deg`` about its own origin, then moved by ``offset`` (mm)."""

    part: str
    key: str
    rotation_deg: float
    offset: tuple[float, float]


@dataclass(frozen=True)
class Sheet:
    """One nested sheet: its size (mm), placements, the share of its area the parts take, and the
    corner of it the nest uses, from (0, 0) with the edge gap (mm): the rest is offcut."""

    size_mm: tuple[float, float]
    placements: tuple[Placement, ...]
    utilisation: float
    used_mm: tuple[float, float]


def placed_outline(outline: np.ndarray, rotation_deg: float, offset: tuple[float, float]) -> np.ndarray:
    """The (n, 2) outline turned counter-clockwise by ``rotation_deg`` about the origin, then moved (mm)."""
    a = math.radians(rotation_deg)
    c, s = math.cos(a), math.sin(a)
    return outline @ np.array([[c, s], [-s, c]]) + np.asarray(offset)


def _solve(items: list[NestItem], demand: dict[str, int], height: float, gap: float,
           evaluations: int) -> list[tuple[str, float, tuple[float, float]]]:
    """One sparrow run: (key, rotation, translation) of every copy in a strip ``height`` high."""
    sp_items = [spyrrow.Item(it.key, [(float(p[0]), float(p[1])) for p in it.outline], demand=demand[it.key],
                             allowed_orientations=list(ORIENTATIONS))
                for it in items if demand[it.key] > 0]
    instance = spyrrow.StripPackingInstance("sheet", strip_height=height, items=sp_items)
    config = spyrrow.StripPackingConfig(seed=SEED, max_evaluations=evaluations, total_computation_time=TIME_LIMIT_S,
                                        num_workers=1, min_items_separation=gap if gap > 0 else None)
    solution = instance.solve(config)
    return [(pi.id, float(pi.rotation), (float(pi.translation[0]), float(pi.translation[1])))
            for pi in solution.placed_items]


def nest(items: list[NestItem], sheet: tuple[float, float], gap: float, *, evaluations: int) -> list[Sheet]:
    """Nest every copy of every item on sheets of ``sheet`` (w, h) mm, ``gap`` apart and from the edges.

    Args:
        items: the outlines and the parts cut from each; each must fit the sheet.
        sheet: sheet width and height, mm.
        gap: least distance between parts and to the sheet's edge, mm.
        evaluations: sparrow's evaluation budget for each run (with the fixed seed: repeatable).

    Raises:
        ValueError: an item does not fit the sheet, or the nester places nothing.
    """
    room_w, room_h = sheet[0] - 2.0 * gap, sheet[1] - 2.0 * gap
    by_key = {it.key: it for it in items}
    left = {it.key: list(it.parts) for it in items}
    sheets: list[Sheet] = []
    while any(left.values()):
        demand = {k: len(v) for k, v in left.items()}
        placed = _solve([by_key[k] for k in left if left[k]], demand, room_h, gap, evaluations)
        keep = []
        for key, rot, off in placed:
            xy = placed_outline(by_key[key].outline, rot, off)
            if xy[:, 0].max() <= room_w + 1e-6:
                keep.append((key, rot, off, xy))
        if not keep:
            raise ValueError("the nester placed no part within the sheet")
        keep.sort(key=lambda t: (round(t[3][:, 0].min(), 6), round(t[3][:, 1].min(), 6), t[0]))
        placements = []
        area = 0.0
        for key, rot, off, _ in keep:
            name = left[key].pop(0)
            placements.append(Placement(name, key, rot, (off[0] + gap, off[1] + gap)))
            area += by_key[key].area_mm2
        corner = np.vstack([xy for *_, xy in keep]).max(axis=0) + 2.0 * gap
        sheets.append(Sheet((float(sheet[0]), float(sheet[1])), tuple(placements), area / (sheet[0] * sheet[1]),
                            (float(min(corner[0], sheet[0])), float(min(corner[1], sheet[1])))))
    return sheets
