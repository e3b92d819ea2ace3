"""2D profiles: contours with true arcs, involute gears, gear pairs, plates."""
