"""Solids: plate parts extruded from 2D profiles with manifold3d."""
