"""Every STL reloads watertight with the volume of its analytic solid."""

from __future__ import annotations

import math

import pytest
import trimesh

from geomgen.profiles.contour import profile_area



def test_part_names_are_unique(seedmeter_assembly):
    names = [p.name for p in seedmeter_assembly.parts]
    # each side: 9 plates and gears, the housing's flange, its sun shaft; the sun shaft's, the port
    # plate's, the frame's and the end plate's two sets of screws; 4 manifolds, the hopper; the
    # right carrier's sprocket, its screws and spacers
    assert len(names) == len(set(names)) == 2 * 16 + 4 + 1 + 3
    assert set(seedmeter_assembly.placements) == set(names)


def test_every_stl_reloads_watertight_with_analytic_volume(seedmeter_out, seedmeter_assembly):
    for part in seedmeter_assembly.parts:
        mesh = trimesh.load_mesh(seedmeter_out / "stl" / f"{part.name.replace('/', '__')}.stl", process=True)
        assert mesh.is_watertight, part.name
        assert mesh.is_winding_consistent, part.name
        assert mesh.volume > 0
        if part.profile is not None:
            analytic = profile_area(part.profile) * part.thickness
            assert mesh.volume == pytest.approx(analytic, rel=0.005), part.name


def test_carrier_volume_closed_form(seedmeter_out, seedmeter_params):
    cr, gt = seedmeter_params.carrier, seedmeter_params.gear_train
    holes = (cr.sun_shaft_bore + cr.fit_clearance) ** 2 + gt.N * (cr.planet_shaft_bore + cr.fit_clearance) ** 2
    expected = math.pi * (cr.outer_radius ** 2 - holes / 4.0) * cr.thickness
    mesh = trimesh.load_mesh(seedmeter_out / "stl" / "left__carrier_plate.stl")
    assert mesh.volume == pytest.approx(expected, rel=0.005)


def test_gear_volume_between_root_and_tip_discs(seedmeter_assembly, seedmeter_params):
    gt = seedmeter_params.gear_train
    sun = seedmeter_assembly.part("left/sun_gear")
    bore = math.pi * (gt.sun_bore / 2) ** 2
    rf, ra = gt.m * (gt.Z1 / 2 - gt.hf), gt.m * (gt.Z1 / 2 + gt.ha)
    area = sun.volume / gt.b
    assert math.pi * rf ** 2 - bore < area < math.pi * ra ** 2 - bore
    # about half the annulus between root and tip is tooth
    tooth_share = (area + bore - math.pi * rf ** 2) / (math.pi * (ra ** 2 - rf ** 2))
    assert 0.4 < tooth_share < 0.6


def test_planets_mesh_the_sun_without_overlap(seedmeter_assembly):
    from geomgen.parts.solid import to_manifold

    def placed(name):
        m = seedmeter_assembly.placements[name].matrix()
        return to_manifold(seedmeter_assembly.part(name)).transform(m[:3, :])

    sun = placed("left/sun_gear")
    for i in range(1, 5):
        overlap = (sun ^ placed(f"left/planet_gear_{i}")).volume()
        assert overlap < 1e-6, i
    # the same check sees a planet turned half a pitch, tooth on tooth
    name = "left/planet_gear_2"
    m = seedmeter_assembly.placements[name].matrix()
    turned = to_manifold(seedmeter_assembly.part(name)).rotate((0.0, 0.0, 180.0 / 39)).transform(m[:3, :])
    assert (sun ^ turned).volume() > 10.0


@pytest.mark.parametrize("length", [16.0, 30.0, 95.0, 150.0])
def test_a_manifold_of_any_needle_length_is_the_booleans_solid(length):
    """The manifold's mesh is its reference needles' with the tips moved to ``length``: the same
    vertices, volume and closed surface as the booleans give for that length."""
    import numpy as np

    from geomgen.parts.manifold import needle_manifold, needle_manifold_part
    dims = dict(d_inner=20.0, wall=2.0, z0=-40.0, z1=40.0, needle_z=[-35.0, 35.0], L=length, d_bore=10.0,
                needle_wall=1.0, cap=1.5, D_x=2.0)
    part = needle_manifold_part(**dims, tol=0.01, color=(1.0, 1.0, 1.0))
    solid = needle_manifold(**dims, tol=0.01).to_mesh64()
    booleans = np.unique(np.round(np.asarray(solid.vert_properties)[:, :3], 9), axis=0)
    assert np.array_equal(np.unique(np.round(part.vertices, 9), axis=0), booleans)
    mesh = trimesh.Trimesh(part.vertices, part.faces, process=False)
    assert mesh.is_watertight and mesh.is_winding_consistent
    assert part.volume == pytest.approx(needle_manifold(**dims, tol=0.01).volume(), rel=1e-12)
    assert mesh.volume == pytest.approx(part.volume, rel=1e-12)
    assert part.vertices[:, 0].max() == pytest.approx(length, abs=1e-9)


def test_a_needle_too_short_to_leave_the_tube_is_refused():
    from geomgen.parts.manifold import needle_manifold_part
    with pytest.raises(ValueError, match="too short"):
        needle_manifold_part(d_inner=20.0, wall=2.0, z0=-40.0, z1=40.0, needle_z=[0.0], L=12.5, d_bore=10.0,
                             needle_wall=1.0, cap=1.5, D_x=2.0, tol=0.01, color=(1.0, 1.0, 1.0))
