"""Which versions made a report: Python and the libraries whose releases change the geometry,
the sweep or the files (report.json ``provenance``).  Two reports that differ can be told
apart by it; the same versions on any machine give the same bytes."""

from __future__ import annotations

import platform
from importlib import metadata

PACKAGES: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("numpy", ("numpy",)),
    ("scipy", ("scipy",)),
    ("trimesh", ("trimesh",)),
    ("manifold3d", ("manifold3d",)),
    ("python-fcl", ("python-fcl",)),
    ("usd-core", ("usd-core",)),
    ("shapely", ("shapely",)),
    ("ezdxf", ("ezdxf",)),
    ("spyrrow", ("spyrrow",)),
    ("OCP", ("cadquery-ocp-novtk", "cadquery-ocp")),
)
"""(name in the report, distributions that provide it, first found wins)."""


def _version(dists: tuple[str, ...]) -> str | None:
    for dist in dists:
        try:
            return metadata.version(dist)
        except metadata.PackageNotFoundError:
            continue
    return None


def provenance() -> dict[str, object]:
    """{"python": "3.11.7", "packages": {name: version or None}}: what produced this report.

    The names are ``PACKAGES``' (OCP from whichever of its wheels is installed); None where
    a package is not installed."""
    return {"python": platform.python_version(),
            "packages": {name: _version(dists) for name, dists in PACKAGES}}
