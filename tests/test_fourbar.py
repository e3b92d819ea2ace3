"""The pick-up device's four-bar (seed 001) solved by circle intersection."""

from __future__ import annotations

import math

import numpy as np
import pytest

from geomgen.kinematics.fourbar import (FourBar, closure_residual, grashof, published_residuals,
                                        solve_pose, transmission_angle, working_range)

PUBLISHED = FourBar(75.10, 122.08, 100.42, 171.32, 335.26, -math.radians(13.5))


def test_solved_linkage_closes_at_every_pose():
    branch, pose = working_range(PUBLISHED, math.radians(30.0), 0.0)
    assert closure_residual(PUBLISHED, pose).max() < 1e-9
    # arm angle 30 deg from the vertical at pick-up (perpendicular to the 30 deg tray), 0 upright
    u = (pose["E"] - pose["C"]) / PUBLISHED.l5
    assert math.degrees(math.atan2(u[0, 0], -u[0, 1])) == pytest.approx(30.0, abs=1e-9)
    assert math.degrees(math.atan2(u[-1, 0], -u[-1, 1])) == pytest.approx(0.0, abs=1e-9)
    # D lies on the arm between C and E
    t = np.einsum("ij,ij->i", pose["D"] - pose["C"], u)
    assert t == pytest.approx(np.full(len(t), PUBLISHED.l2))


def test_branch_keeps_the_transmission_angle():
    branch, pose = working_range(PUBLISHED, math.radians(30.0), 0.0)
    other = solve_pose(PUBLISHED, pose["psi"], -branch)
    assert transmission_angle(PUBLISHED, pose).min() > 50.0
    assert transmission_angle(PUBLISHED, other).min() < transmission_angle(PUBLISHED, pose).min()


def test_unreachable_linkage_is_refused():
    short = FourBar(20.0, 122.08, 100.42, 171.32, 335.26, -math.radians(13.5))
    with pytest.raises(ValueError, match="cannot move the arm"):
        working_range(short, math.radians(30.0), 0.0)


def test_published_angles_do_not_close():
    r0, r1 = published_residuals(PUBLISHED, *map(math.radians, (120.66, 81.01, 55.53, 19.35)))
    # SPEC.md: the published angle set does not satisfy the loop closure with these lengths
    assert r0 > 1.0 and r1 > 1.0


def test_grashof_class():
    assert grashof(PUBLISHED).startswith("non-Grashof")
    assert grashof(FourBar(20, 80, 70, 90, 100, 0.0)) == "Grashof crank-rocker"
