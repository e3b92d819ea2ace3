"""A joint between two parts: its kind, its standard element, its fit and how it is checked.

Pure: ``Joint`` rows go to ``report.json`` ``manufacturing.joints[]``; ``reach`` walks the joint
graph from the frame.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

KINDS = ("revolute", "fixed", "slider")
FRAME = "frame"
"""The machine's frame, which holds the mechanism: the root of the joint graph (not made here)."""


@dataclass(frozen=True)
class Seat:
    """Where a joint's pin, shaft or bearing sits in a part's profile, for the joint check.

    Attributes:
        part: the part it is carried by (the pin's or shaft's part).
        centre: (x, y) of its axis in that part's frame, mm.
        radius: its radius, mm.
        in_part: the part whose profile holds the bore or slot it runs in.
        min_gap: the least radial gap it must keep to that profile's material, mm (0 for a seat
            it is pressed into, half the fit's least clearance for a running fit).
        max_gap: for a contact (a roller on its cam), the most it may lie off the profile, mm;
            None where it may lie any distance off.
    """

    part: str
    centre: tuple[float, float]
    radius: float
    in_part: str
    min_gap: float
    max_gap: float | None = None


@dataclass(frozen=True)
class Joint:
    """One joint.

    Attributes:
        joint: its name.
        parts: the part it holds and the part (or ``FRAME``) that holds it.
        kind: ``revolute``, ``fixed`` or ``slider``.
        element: the standard element, by designation (``bearing 6001-2RS 12x28x8``).
        fit: (bore zone, shaft zone) of ISO 286, e.g. ("H7", "g6"); a bearing's ring takes the
            place of the zone it replaces (``"ISO 492"``); None where no fit is made (screws).
        bore_mm, shaft_mm: nominal diameters of the fit, mm.
        clearance_um: (min, max) clearance of the fit from ISO 286-2 (and ISO 492), um;
            negative is interference.
        why: how the element was chosen (the template's ``[hardware]``, or the rule geomgen used).
        seats: the seats the joint check follows over the cycle.
        housing_clearance_um: for a bearing, the (min, max) clearance of its outer ring in the
            housing's seat (ISO 286 and ISO 492), um; ``clearance_um`` is then its inner ring's
            on the shaft.
    """

    joint: str
    parts: tuple[str, str]
    kind: str
    element: str
    fit: tuple[str, str] | None = None
    bore_mm: float | None = None
    shaft_mm: float | None = None
    clearance_um: tuple[float, float] | None = None
    why: str = ""
    seats: tuple[Seat, ...] = field(default_factory=tuple)
    housing_clearance_um: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"joint {self.joint!r}: kind {self.kind!r} is not one of {KINDS}")

    def row(self) -> dict:
        """The joint as a row of ``manufacturing.joints[]``."""
        return {"joint": self.joint, "parts": list(self.parts), "kind": self.kind, "element": self.element,
                "fit": None if self.fit is None else {"bore": self.fit[0], "shaft": self.fit[1],
                                                      "pair": f"{self.fit[0]}/{self.fit[1]}"},
                "bore_mm": self.bore_mm, "shaft_mm": self.shaft_mm,
                "clearance_um": None if self.clearance_um is None else list(self.clearance_um),
                **({} if self.housing_clearance_um is None else
                   {"housing_clearance_um": list(self.housing_clearance_um)}),
                "why": self.why}


def reach(joints: tuple[Joint, ...] | list[Joint], root: str = FRAME) -> set[str]:
    """Every part the joint graph joins to ``root``, by a breadth-first walk."""
    nbrs: dict[str, set[str]] = {}
    for j in joints:
        a, b = j.parts
        nbrs.setdefault(a, set()).add(b)
        nbrs.setdefault(b, set()).add(a)
    seen, todo = {root}, deque([root])
    while todo:
        for n in sorted(nbrs.get(todo.popleft(), ())):
            if n not in seen:
                seen.add(n)
                todo.append(n)
    return seen
