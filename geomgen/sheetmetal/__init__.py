"""Sheet-metal parts: formed solids and their flat patterns, from the textbook formulas.

Pure: each part is a formed ``Shape`` (what the STEP and the sweep use) and a flat
pattern (a ``PlateProfile`` with ``BendLine``\\ s, what the laser cuts and the nester
places), computed from the same dimensions.  The bend allowance is BA = theta (r + K t)
(``bends``).
"""
