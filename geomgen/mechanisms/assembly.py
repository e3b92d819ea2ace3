"""What a mechanism hands to the exporters: parts, their placements, derived data."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from geomgen.parts.solid import Part


@dataclass(frozen=True)
class Placement:
    """Rigid placement of a part in the machine frame: a turn about z, then a translation.

    Attributes:
        translate: (3,) mm.
        rotate_z: turn about the part frame's z axis, deg.
    """

    translate: tuple[float, float, float]
    rotate_z: float = 0.0

    def matrix(self) -> np.ndarray:
        """The 4x4 column-vector transform (mm)."""
        a = np.radians(self.rotate_z)
        c, s = np.cos(a), np.sin(a)
        m = np.eye(4)
        m[:2, :2] = [[c, -s], [s, c]]
        m[:3, 3] = self.translate
        return m


@dataclass(frozen=True)
class Assembly:
    """A built mechanism.

    Attributes:
        mechanism: ``"planter"``, ``"pickup"`` or ``"seedmeter"``.
        parts: every part, in a stable order.
        placements: each part's placement, by part name.
        derived: computed dimensions for ``report.json`` (units in the key names).
        references: published figures, shown beside ours, never as ours.
        warnings: things the designer should read.
    """

    mechanism: str
    parts: tuple[Part, ...]
    placements: dict[str, Placement]
    derived: dict[str, Any]
    references: dict[str, Any] = field(default_factory=dict)
    warnings: tuple[str, ...] = ()
