"""The standard tables in ``data/`` (ISO 286-2, ISO 492, ISO 15, ISO 4379, ISO 4762 with ISO 273
and ISO 2306, DIN 471/472, ISO 2338, ISO 606), read once; every lookup raises ``ValueError`` for a size
the table does not hold."""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from functools import cache
from importlib import resources

SIZE_RANGES = ((0.0, 3.0), (3.0, 6.0), (6.0, 10.0), (10.0, 18.0), (18.0, 30.0), (30.0, 50.0))
"""ISO 286-2's nominal size ranges (over, up to] that ``iso286.csv`` holds, mm."""


@cache
def _rows(name: str) -> tuple[dict[str, str], ...]:
    """The rows of ``data/<name>``, read once (callers only read them)."""
    text = resources.files("geomgen.joints").joinpath("data", name).read_text(encoding="utf-8")
    lines = [ln for ln in text.splitlines() if ln and not ln.startswith("#")]
    return tuple(csv.DictReader(io.StringIO("\n".join(lines))))


def _floats(text: str) -> tuple[float, ...]:
    return tuple(float(v) for v in text.split())


def size_range(size_mm: float) -> int:
    """Index of the ISO 286 range (over, up to] holding ``size_mm``.

    Raises:
        ValueError: the size is outside 0 < size <= 50 mm.
    """
    for i, (lo, hi) in enumerate(SIZE_RANGES):
        if lo < size_mm <= hi:
            return i
    raise ValueError(f"nominal size {size_mm:g} mm is outside the ISO 286 table held (0 to 50 mm)")


@cache
def iso286() -> dict[tuple[str, str], tuple[str, ...]]:
    """(kind, name) -> its six values as text, one per ``SIZE_RANGES`` entry."""
    cols = [f"{lo:g}-{hi:g}" for lo, hi in SIZE_RANGES]
    return {(r["kind"], r["name"]): tuple(r[c] for c in cols) for r in _rows("iso286.csv")}


@cache
def iso492() -> list[tuple[str, float, float, float, float]]:
    """(ring, over, up to, upper um, lower um) rows of the normal tolerance class."""
    return [(r["ring"], float(r["over"]), float(r["upto"]), float(r["upper"]), float(r["lower"]))
            for r in _rows("iso492.csv")]


@dataclass(frozen=True)
class Bearing:
    """A deep-groove ball bearing of ISO 15: designation, dimension series, d x D x B (mm)."""

    designation: str
    series: str
    d: float
    D: float
    B: float


@cache
def bearings() -> tuple[Bearing, ...]:
    """ISO 15 deep-groove ball bearings, in the table's order."""
    return tuple(Bearing(r["designation"], r["series"], float(r["d"]), float(r["D"]), float(r["B"]))
                 for r in _rows("iso15.csv"))


@dataclass(frozen=True)
class Bush:
    """A copper alloy bush of ISO 4379 form C: d1 x d2 (mm) and its standard lengths (mm)."""

    d1: float
    d2: float
    lengths: tuple[float, ...]


@cache
def bushes() -> tuple[Bush, ...]:
    """ISO 4379 form C bushes."""
    return tuple(Bush(float(r["d1"]), float(r["d2"]), _floats(r["lengths"])) for r in _rows("iso4379.csv"))


@dataclass(frozen=True)
class Screw:
    """An ISO 4762 thread size: head diameter dk and height k, socket s, standard lengths, and
    its holes: ISO 273 clearance (fine, medium, coarse) and the ISO 2306 tap drill (mm)."""

    thread: str
    d: float
    dk: float
    k: float
    s: float
    lengths: tuple[float, ...]
    hole_fine: float
    hole_medium: float
    hole_coarse: float
    tap_drill: float


@cache
def screws() -> tuple[Screw, ...]:
    """ISO 4762 sizes M3 to M10."""
    return tuple(Screw(r["thread"], float(r["d"]), float(r["dk"]), float(r["k"]), float(r["s"]),
                       _floats(r["lengths"]), float(r["hole_fine"]), float(r["hole_medium"]),
                       float(r["hole_coarse"]), float(r["tap_drill"])) for r in _rows("iso4762.csv"))


def screw(thread: str) -> Screw:
    """The ISO 4762 size ``thread`` (``"M4"``).

    Raises:
        ValueError: a size the table does not hold.
    """
    for s in screws():
        if s.thread == thread:
            return s
    raise ValueError(f"screw {thread!r} is not in the ISO 4762 table (M3 to M10)")


@dataclass(frozen=True)
class Ring:
    """A DIN 471 (shaft) or DIN 472 (bore) retaining ring: nominal d, thickness s, groove
    diameter g and groove width m (mm)."""

    standard: str
    d: float
    s: float
    g: float
    m: float

    @property
    def designation(self) -> str:
        """``DIN 471 12x1``."""
        return f"{self.standard} {self.d:g}x{self.s:g}"


def ring(standard: str, d: float) -> Ring:
    """The retaining ring of ``standard`` (``"DIN 471"`` or ``"DIN 472"``) for diameter ``d`` mm.

    Raises:
        ValueError: a size the table does not hold.
    """
    for r in _rows("din471.csv"):
        if r["standard"] == standard and abs(float(r["d"]) - d) < 1e-9:
            return Ring(standard, float(r["d"]), float(r["s"]), float(r["g"]), float(r["m"]))
    raise ValueError(f"no {standard} retaining ring for {d:g} mm in the table")


def dowel_lengths(d: float) -> tuple[float, ...]:
    """ISO 2338 standard lengths of a dowel of diameter ``d`` mm.

    Raises:
        ValueError: a diameter the table does not hold.
    """
    for r in _rows("iso2338.csv"):
        if abs(float(r["d"]) - d) < 1e-9:
            return _floats(r["lengths"])
    raise ValueError(f"no ISO 2338 dowel of {d:g} mm in the table")


@dataclass(frozen=True)
class Chain:
    """A short-pitch roller chain of ISO 606 (simplex): pitch p, roller diameter d1 max, width
    between inner plates b1 min, pin diameter d2 max, inner plate depth h2 max, transverse pitch
    pt (mm) and the least tensile strength (kN)."""

    designation: str
    p: float
    d1: float
    b1: float
    d2: float
    h2: float
    pt: float
    tensile_kN: float


@cache
def chains() -> tuple[Chain, ...]:
    """ISO 606 roller chains, in the table's order."""
    return tuple(Chain(r["designation"], float(r["p"]), float(r["d1"]), float(r["b1"]), float(r["d2"]),
                       float(r["h2"]), float(r["pt"]), float(r["tensile_kN"])) for r in _rows("iso606.csv"))


def chain(designation: str) -> Chain:
    """The ISO 606 chain ``designation`` (``"08B"``).

    Raises:
        ValueError: a designation the table does not hold (the message names those it holds).
    """
    for c in chains():
        if c.designation == designation:
            return c
    raise ValueError(f"chain {designation!r} is not in the ISO 606 table (allowed: "
                     f"{', '.join(c.designation for c in chains())})")
