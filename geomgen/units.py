"""Units in one place: files and reports use mm, degrees and seconds; code uses radians."""

import math

MM = 1.0
METERS_PER_UNIT = 0.001  # the USD stage's unit is the millimetre
DEG = math.pi / 180.0


def deg(value_rad: float) -> float:
    """Radians to degrees."""
    return value_rad / DEG


def rad(value_deg: float) -> float:
    """Degrees to radians."""
    return value_deg * DEG
