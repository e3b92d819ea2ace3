"""Sampling a parametric curve to a chordal tolerance."""

from __future__ import annotations

from typing import Callable

import numpy as np

Curve = Callable[[np.ndarray], np.ndarray]
"""A curve: parameters (n,) -> points (n, 2)."""


def chord_deviation(curve: Curve, t: np.ndarray, probes: int = 7) -> np.ndarray:
    """Largest distance (mm) of the curve from each chord between consecutive ``t``.

    Args:
        curve: the parametric curve.
        t: (n,) increasing parameters of the vertices.
        probes: interior points checked per segment.

    Returns:
        (n - 1,) the largest probe distance from each chord.
    """
    p = curve(t)
    f = np.linspace(0.0, 1.0, probes + 2)[1:-1]
    tm = t[:-1, None] + (t[1:] - t[:-1])[:, None] * f[None, :]
    q = curve(tm.ravel()).reshape(len(t) - 1, probes, 2)
    a, b = p[:-1], p[1:]
    d = b - a
    length = np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-300)
    rel = q - a[:, None, :]
    cross = np.abs(rel[..., 0] * d[:, None, 1] - rel[..., 1] * d[:, None, 0]) / length[:, None]
    return cross.max(axis=1)


def sample_curve(curve: Curve, t0: float, t1: float, tol: float, *,
                 max_vertices: int = 200_000) -> np.ndarray:
    """Parameters at which ``curve`` on [t0, t1] is sampled so that no chord sags more than ``tol``.

    Segments are halved until every chord is within ``tol`` (mm) of the curve.

    Args:
        curve: parametric curve, vectorised.
        t0, t1: parameter range, t0 < t1.
        tol: chordal tolerance, mm, > 0.
        max_vertices: refuse to sample more finely than this.

    Returns:
        (n,) increasing parameters, first t0 and last t1.
    """
    if tol <= 0:
        raise ValueError("tolerance must be positive")
    if not t1 > t0:
        raise ValueError("sample_curve needs t0 < t1")
    t = np.linspace(t0, t1, 5)
    while True:
        bad = chord_deviation(curve, t) > tol
        if not bad.any():
            return t
        mids = (t[:-1][bad] + t[1:][bad]) / 2.0
        t = np.sort(np.concatenate([t, mids]))
        if len(t) > max_vertices:
            raise ValueError(f"curve needs more than {max_vertices} vertices at tolerance {tol} mm")
