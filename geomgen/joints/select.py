"""Choosing a standard element: the template's choice, checked, or the smallest that fits.

Pure; raises ``ValueError`` with what did not fit, which the mechanism turns into a parameter error.
"""

from __future__ import annotations

from geomgen.joints.tables import Bearing, Bush, bearings, bushes

LOAD_SERIES = {"light": ("18", "19", "10", "02"), "medium": ("10", "02"), "heavy": ("02",)}
"""ISO 15 dimension series each load class accepts, lightest first."""


def pick_bearing(d: float, *, width_max: float, outer_max: float, load_class: str = "light",
                 designation: str | None = None) -> tuple[Bearing, str]:
    """The bearing for a shaft of ``d`` mm in a seat at most ``width_max`` wide and ``outer_max``
    across (mm): the named one, checked, or the one of smallest outside diameter in the load
    class's series.  Returns it and why it was chosen.

    Raises:
        ValueError: the named bearing is unknown or does not fit, or none fits.
    """
    series = LOAD_SERIES[load_class]
    if designation is not None:
        named = [b for b in bearings() if b.designation == designation]
        if not named:
            raise ValueError(f"bearing {designation!r} is not in the ISO 15 table held")
        b = named[0]
        if b.d != d or b.B > width_max + 1e-9 or b.D > outer_max + 1e-9:
            raise ValueError(f"bearing {designation} ({b.d:g}x{b.D:g}x{b.B:g}) does not fit a {d:g} mm shaft in "
                             f"a seat {width_max:g} mm wide and {outer_max:g} mm across")
        return b, "named in [hardware]"
    fits = [b for b in bearings() if b.d == d and b.series in series and b.B <= width_max + 1e-9
            and b.D <= outer_max + 1e-9]
    if not fits:
        raise ValueError(f"no ISO 15 bearing of series {', '.join(series)} ({load_class} load) fits a {d:g} mm "
                         f"shaft in a seat {width_max:g} mm wide and {outer_max:g} mm across")
    b = min(fits, key=lambda q: (q.D, q.B))
    return b, (f"the smallest ISO 15 bearing on {d:g} mm, of series {', '.join(series)} ({load_class} load), that "
               f"fits {width_max:g} mm of width and {outer_max:g} mm across")


def pick_bush(d: float, *, length_max: float) -> tuple[Bush, float, str]:
    """The ISO 4379 bush on ``d`` mm and its longest standard length within ``length_max`` (mm).

    Raises:
        ValueError: no bush of that bore, or none short enough.
    """
    for b in bushes():
        if b.d1 == d:
            lengths = [x for x in b.lengths if x <= length_max + 1e-9]
            if lengths:
                return b, max(lengths), f"the ISO 4379 bush on {d:g} mm, longest within {length_max:g} mm"
    raise ValueError(f"no ISO 4379 bush on {d:g} mm within {length_max:g} mm")


def standard_length(lengths: tuple[float, ...], need: float) -> float:
    """The shortest of ``lengths`` (mm) at least ``need``.

    Raises:
        ValueError: none is long enough.
    """
    for x in lengths:
        if x >= need - 1e-9:
            return x
    raise ValueError(f"no standard length of {need:g} mm or more in {lengths}")
