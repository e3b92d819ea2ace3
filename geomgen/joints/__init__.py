"""Joints: the standard elements that join the parts (bearings, bushes, shafts, screws, rings,
dowels), their ISO 286 fits, the axial stacks of the shafts, and the checks of the joints the
interference sweep does not walk.

The standard tables are kept as data in ``data/`` with their sources; ``tables`` reads them.
"""
