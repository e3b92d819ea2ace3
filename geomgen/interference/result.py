"""The sweep's verdict on one pair, as the sweep hands it to the report."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from geomgen.interference.narrow import Queries


@dataclass
class PairResult:
    """The sweep's verdict on one pair.

    Attributes:
        a, b: part names.  kind: the pair's kind (see PairSpec).
        min_clearance_mm: smallest distance measured; negative: the penetration depth.
        phase_deg: the phase of that minimum (of the deepest overlap when colliding).
        collides: the parts overlap, or one lies inside the other, at some phase.
        contained: one part lies wholly inside the other at some phase.
        colliding_ranges_deg: [first, last] colliding phases of each run, deg.
        penetration_volume_mm3: intersection volume at the worst phase (colliding pairs).
        certified_min_mm: proven lower bound on the distance at every phase of the cycle
            (clear pairs; None for a joint, certified by its symmetry, or a colliding pair).
        queries: the narrow-phase queries spent on the pair.
        phases_evaluated: distinct phases where a narrow-phase query ran.
        point: centre of the intersection at the worst phase (colliding pairs), mm.
        samples: the phases (deg) and clearances (mm, 0 where colliding) the sweep measured.
        window_deg: [start, end) phases the pair was checked over, deg; None: the whole cycle.
        period_deg: the relative motion's period (a gear mesh: one tooth), deg, or None.
    """

    a: str
    b: str
    kind: str
    min_clearance_mm: float
    phase_deg: float
    collides: bool
    contained: bool = False
    colliding_ranges_deg: list[tuple[float, float]] = field(default_factory=list)
    penetration_volume_mm3: float = 0.0
    certified_min_mm: float | None = None
    queries: Queries = field(default_factory=Queries)
    phases_evaluated: int = 0
    point: tuple[float, float, float] | None = None
    samples: tuple[np.ndarray, np.ndarray] | None = field(default=None, repr=False, compare=False)
    window_deg: tuple[float, float] | None = None
    period_deg: float | None = None

    @property
    def distance_queries(self) -> int:
        """Distance queries spent on the pair (by FCL or in 2D)."""
        return self.queries.distance + self.queries.planar_distance
