"""DXF cut profiles for the laser cutter: one file per plate part, and nested sheets.

R2000, millimetres ($INSUNITS = 4).  Layer CUT holds only closed LWPOLYLINEs
(true arcs as bulges, each split so that its chord sags less than the tolerance,
for readers that ignore bulges) and CIRCLEs for round holes and round outlines.  A
sheet-metal flat pattern adds layer BEND: each bend line, drawn there and back, with its
angle, direction and inside radius as XDATA (application ``GEOMGEN``).  Layer ENGRAVE holds the part
label as glyph outlines, each drawn there and back as an open LWPOLYLINE so that
it encloses no area: importers that read every layer (OpenSCAD) see no extra
shape, and no TEXT entity needs a font on the cutter.
"""

from __future__ import annotations

import contextlib
from pathlib import Path
from typing import Any, Callable, Iterator

import ezdxf
import numpy as np
from ezdxf.layouts import Modelspace

from geomgen.export.oserrors import writing
from geomgen.profiles.contour import PlateProfile, as_circle, split_arcs
from geomgen.profiles.kerf import kerf_offset
from geomgen.profiles.label import label_strokes, note_strokes

CUT = "CUT"
ENGRAVE = "ENGRAVE"
BEND = "BEND"
APPID = "GEOMGEN"
"""The XDATA application of each bend line: its angle, direction and inside radius."""


@contextlib.contextmanager
def _fixed_metadata() -> Iterator[None]:
    """ezdxf writes fixed dates and GUIDs inside this block, so files are byte-identical."""
    old = ezdxf.options.write_fixed_meta_data_for_testing
    ezdxf.options.write_fixed_meta_data_for_testing = True
    try:
        yield
    finally:
        ezdxf.options.write_fixed_meta_data_for_testing = old


def _new_doc(*, bends: bool = False) -> ezdxf.document.Drawing:
    """An R2000 drawing in mm with the CUT and ENGRAVE layers, and BEND where a part has bends."""
    doc = ezdxf.new("R2000")
    doc.units = ezdxf.units.MM
    doc.layers.add(CUT, color=1)
    doc.layers.add(ENGRAVE, color=5)
    if bends:
        doc.layers.add(BEND, color=3)
        doc.appids.add(APPID)
    return doc


def _placer(rotation_deg: float, offset: tuple[float, float]) -> Callable[[Any], np.ndarray]:
    """(n, 2) points -> the same turned counter-clockwise by ``rotation_deg`` about the origin, then moved."""
    a = np.radians(rotation_deg)
    rot = np.array([[np.cos(a), np.sin(a)], [-np.sin(a), np.cos(a)]])
    return lambda xy: np.asarray(xy, dtype=float) @ rot + np.asarray(offset, dtype=float)


def add_profile(msp: Modelspace, profile: PlateProfile, label_profile: PlateProfile, *, tol: float,
                rotation_deg: float = 0.0, offset: tuple[float, float] = (0.0, 0.0)) -> None:
    """Add a (kerf-offset) profile's cut contours and its label to a modelspace, placed rigidly.

    Args:
        msp: the ezdxf modelspace.
        profile: the contours to cut, mm.
        label_profile: the nominal profile the label is fitted into.
        tol: chordal tolerance, mm.
        rotation_deg: counter-clockwise turn about the profile's origin, deg (no mirror, so bulges keep).
        offset: translation after the turn, mm.
    """
    place = _placer(rotation_deg, offset)
    for c in (profile.outer, *profile.holes):
        circle = as_circle(c)
        if circle is not None:   # a round contour is cut as a CIRCLE: every reader gets it exact
            centre = place([[circle.cx, circle.cy]])[0]
            msp.add_circle((float(centre[0]), float(centre[1])), circle.r, dxfattribs={"layer": CUT})
            continue
        c = split_arcs(c, tol)
        xy = place(c.xy)
        pts = [(float(x), float(y), float(b)) for (x, y), b in zip(xy, c.bulge)]
        msp.add_lwpolyline(pts, format="xyb", close=True, dxfattribs={"layer": CUT})
    for hole in profile.circles:
        centre = place([[hole.cx, hole.cy]])[0]
        msp.add_circle((float(centre[0]), float(centre[1])), hole.r, dxfattribs={"layer": CUT})
    for bend in profile.bends:
        # drawn there and back, like the labels, so that it encloses no area; what it does
        # rides along as XDATA: the note, then the angle (deg), direction and inside radius (mm)
        a, b = place([bend.a, bend.b])
        line = msp.add_lwpolyline([tuple(map(float, a)), tuple(map(float, b)), tuple(map(float, a))],
                                  dxfattribs={"layer": BEND})
        line.set_xdata(APPID, [(1000, bend.note()), (1040, float(bend.angle_deg)), (1000, bend.direction),
                               (1040, float(bend.inside_radius_mm))])
    label = label_strokes(label_profile, tol)
    for glyph in [*label, *note_strokes(label_profile, tol, avoid=label)]:
        if len(glyph) > 1 and np.allclose(glyph[0], glyph[-1]):
            glyph = glyph[:-1]
        there_and_back = place(np.vstack([glyph, glyph[-2::-1]]))
        msp.add_lwpolyline([tuple(map(float, p)) for p in there_and_back], dxfattribs={"layer": ENGRAVE})


def _save(doc: ezdxf.document.Drawing, path: Path) -> None:
    """Audit and write a drawing with fixed metadata."""
    auditor = doc.audit()
    if auditor.has_errors:
        raise ValueError(f"{path.name}: ezdxf audit found {len(auditor.errors)} errors")
    with writing(path), open(path, "wt", encoding="utf-8", newline="\n") as fh:
        doc.write(fh)


def write_dxf(profile: PlateProfile, path: Path, *, kerf: float = 0.0, tol: float = 0.01) -> None:
    """Write one plate profile as a DXF cut file.

    Args:
        profile: the part's 2D profile, mm.
        path: the file to write.
        kerf: laser kerf width, mm; outer contours grow and holes shrink by half of it.
        tol: chordal tolerance for contours turned into chords by the kerf offset, mm.

    Raises:
        KerfError: the kerf closes a contour or a hole.
        ValueError: the audit finds an error.
    """
    prof = kerf_offset(profile, kerf, tol)
    with _fixed_metadata():
        doc = _new_doc(bends=bool(profile.bends))
        add_profile(doc.modelspace(), prof, profile, tol=tol)
        _save(doc, path)


def write_sheet_dxf(placed: list[tuple[PlateProfile, float, tuple[float, float]]], path: Path, *,
                    kerf: float = 0.0, tol: float = 0.01) -> None:
    """Write a nested sheet: each (profile, rotation deg, offset mm) cut where the nester put it.

    Same dialect as ``write_dxf``; the kerf offset is applied to each part as there.

    Raises:
        KerfError: the kerf closes a contour or a hole.
        ValueError: the audit finds an error.
    """
    with _fixed_metadata():
        doc = _new_doc(bends=any(profile.bends for profile, _, _ in placed))
        msp = doc.modelspace()
        for profile, rotation, offset in placed:
            add_profile(msp, kerf_offset(profile, kerf, tol), profile, tol=tol, rotation_deg=rotation,
                        offset=offset)
        _save(doc, path)


def arc_count(profile: PlateProfile) -> int:
    """Number of bulged (true arc) segments in the profile's contours."""
    return sum(int(np.count_nonzero(c.bulge)) for c in (profile.outer, *profile.holes))

