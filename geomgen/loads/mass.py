"""Mass, centre and moment of inertia of each part, from its solid and its material's density.

A part's mesh is a closed solid in its own frame (mm).  Its mass is the solid's volume times
the density of its material (``geomgen/strength/data/materials.csv``); a bought part (a screw set, a bearing, a
cylinder) takes the density of its material where it is made of one (screws: steel), else
an estimate: its envelope (the mesh the sweep uses) at the density of aluminium, the
usual barrel material, flagged as estimated, since no catalogue mass is held for it.
Parts that belong to the field and not the machine (plugs, blocks, the tray) have no mass
here.
"""

from __future__ import annotations

from dataclasses import dataclass

from geomgen.parts.inertia import mesh_props
from geomgen.parts.solid import Part
from geomgen.strength import materials as mt
from geomgen.strength.bearing import rating

BOUGHT_MATERIAL = {"screw": "screw 8.8", "bearing": "bearing 100Cr6", "bush": "steel", "pin": "steel",
                   "spacer": "steel"}
"""The material a bought item of a kind is made of, for its density (ISO 4762 screws of
property class 8.8, ISO 2338 pins, deep-groove bearings: steel)."""

NOT_MACHINE = frozenset({"plug", "block", "tray", "seedling"})
"""Kinds of parts that are the field's, not the machine's: they carry no mass here."""


@dataclass(frozen=True)
class MassProps:
    """One part's mass properties in its own frame.

    Attributes:
        mass_kg: its mass, kg.
        centre_mm: (3,) its centre of mass, mm, part frame.
        izz_kg_m2: its moment of inertia about the z axis through its centre, kg m^2.
        density_kg_m3: the density used (its catalogue mass over its envelope for a bought item).
        source: where the density or the mass comes from.
    """

    mass_kg: float
    centre_mm: tuple[float, float, float]
    izz_kg_m2: float
    density_kg_m3: float
    source: str


def density(material: str) -> tuple[float, str]:
    """(kg/m^3, source) of a material named in a template (``"steel S355"``), from the
    materials table (``geomgen.strength.materials``).

    Raises:
        ValueError: the table holds no such material.
    """
    m = mt.material(material)
    return m.density, m.source


def _catalogue_mass(part: Part) -> tuple[float, str] | None:
    """(kg, source) of a bought bearing whose catalogue row gives its mass, else None."""
    if part.kind != "bearing" or part.volume <= 0:
        return None
    words = part.catalogue.split()
    if len(words) < 2 or words[0] != "bearing":
        return None
    try:
        r = rating(words[1].split("-")[0])
    except ValueError:
        return None
    return None if r.mass_kg is None else (r.mass_kg, r.source)


def part_density(part: Part, material: str) -> tuple[float, str]:
    """The density (kg/m^3) a part's solid is given, and its source.

    Raises:
        ValueError: a bought part with no catalogue mass and no known material.
    """
    if material.lower() not in ("bought", "catalogue"):
        return density(material)
    held = _catalogue_mass(part)
    if held is not None:
        mass, source = held
        return mass * part.count / (part.volume * 1e-9), f"catalogue mass {mass:g} kg each ({source}), over its solid"
    if part.kind in BOUGHT_MATERIAL:
        rho, source = density(BOUGHT_MATERIAL[part.kind])
        return rho, f"{part.kind}s of {BOUGHT_MATERIAL[part.kind]}: {source}"
    rho, source = density("aluminium 5083")
    return rho, (f"estimated: no catalogue mass is held for {part.catalogue or part.name!r}, so its envelope "
                 f"is taken as aluminium ({source})")


def mass_props(part: Part, material: str) -> MassProps:
    """The part's mass, centre and inertia from its mesh and its density (``part_density``)."""
    rho, source = part_density(part, material)
    volume, centre, izz_per_rho = mesh_props(part.vertices, part.faces)
    return MassProps(volume * rho * 1e-9, centre, izz_per_rho * rho * 1e-15, rho, source)
