"""Material properties by the name a template spells (``"steel S355"``, ``"PETG"``), from
``data/materials.csv``, each row with its source."""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cache, lru_cache

from geomgen.strength._tables import opt_float, rows


@dataclass(frozen=True)
class Material:
    """One row of the materials table.

    Attributes:
        keys: the words that matched the name (the table's ``keys``).
        density: kg/m^3.
        E: Young's modulus, MPa (None where the source gives none).
        yield_MPa: ReH or Rp0.2, MPa (for printed plastics the Z break stress; None for wire).
        Rm: tensile strength, the least of the standard's range, MPa.
        sigma_Flim: ISO 6336-5 nominal bending stress number, MPa (gear steels only).
        sigma_Hlim: ISO 6336-5 contact stress number, MPa (gear steels only).
        source: the standard or datasheet of the row.
    """

    keys: str
    density: float
    E: float | None
    yield_MPa: float | None
    Rm: float | None
    sigma_Flim: float | None
    sigma_Hlim: float | None
    source: str


@cache
def materials() -> tuple[Material, ...]:
    """The table's rows, in match order."""
    return tuple(Material(r["keys"], float(r["density"]), opt_float(r["E"]), opt_float(r["yield"]),
                          opt_float(r["Rm"]), opt_float(r["sigma_Flim"]), opt_float(r["sigma_Hlim"]),
                          r["source"]) for r in rows("materials.csv"))


@lru_cache(maxsize=1024)
def _words(name: str) -> frozenset[str]:
    return frozenset(w for w in re.split(r"[\s,;()]+", name.lower()) if w)


@lru_cache(maxsize=1024)
def material(name: str) -> Material:
    """The first row of the table all of whose key words are words of ``name``.

    ``"stainless steel 304"`` takes the stainless row, ``"steel C45, ground"`` the C45 row,
    plain ``"steel"`` the generic (S235) row.

    Raises:
        ValueError: no row matches (the message names the material).
    """
    words = _words(name)
    for m in materials():
        if _words(m.keys) <= words:
            return m
    raise ValueError(f"material {name!r} is not in the strength materials table "
                     f"(known words: {', '.join(m.keys for m in materials())})")


def density(name: str) -> float:
    """Density of the material ``name``, kg/m^3.

    Raises:
        ValueError: the material is not in the table.
    """
    return material(name).density
