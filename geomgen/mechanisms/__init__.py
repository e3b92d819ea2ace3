"""Mechanisms: each module turns validated parameters into parts, placements and derived data."""
