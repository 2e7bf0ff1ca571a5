"""Still water stays still whatever the walls look like: the cheap corner (dx = 0.04 m) of
the matrix of `tests/validation/still_water_matrix.py` (wall thickness 1.5–10 dx, faces on
and off the lattice, depths off it), each tank run for 10 s: the fastest fluid particle
stays below 2 % of √(g d), the pressure within 2 % of hydrostatic at depths of 3 dx and
more, nothing is lost and the wall guard never acts.

Before the walls were built for what the fluid beside them needs, a bed five layers thick
with its underside open to the domain pulled the bed's pressure 20 % below hydrostatic
(its middle layer, nearer the dry face, was taken as dry: P = 0 inside the wall), and a
wall thinner than three layers let the fluid through (its far face's front layer, within
the fluid's reach, was free surface, and the guard pushed fluid along that face's normal,
through the wall): the time step collapsed within 0.1 s at dx = 0.04 m.
"""

import pytest

from .tanks import run_still, still_tank

DX = 0.04
CASES = [(1.5, 0.0, 0.30), (2.5, 0.0, 0.30), (2.5, 0.5, 0.33), (3.0, 0.3, 0.30),
         (5.0, 0.0, 0.31), (10.0, 0.7, 0.30)]


@pytest.mark.slow
@pytest.mark.parametrize("thickness, offset, depth", CASES)
def test_still_water_in_tanks_drawn_as_users_draw_them(thickness, offset, depth):
    result = run_still(still_tank(DX, thickness, depth, offset, duration=10.0), depth)
    print(f"t = {thickness} dx, offset {offset} dx, d = {depth} m: {result}")
    assert result["speed"] < 0.02, result
    assert result["pressure"] < 0.02, result
    assert result["lost"] == 0 and result["guard"] == 0, result


@pytest.mark.slow
def test_three_rectangles_and_one_u_polygon_give_the_same_tank():
    import numpy as np

    from isph.particles import from_scene

    a = from_scene(still_tank(0.02, 2.5, 0.3, 0.3, duration=1.0))
    b = from_scene(still_tank(0.02, 2.5, 0.3, 0.3, duration=1.0, u_shape=True))
    for name in ("x", "z", "kind", "ppe_wall", "backing", "nx", "nz"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


@pytest.mark.slow
@pytest.mark.parametrize("sloped_faces", ["lattice", "fitted"])
def test_still_water_beside_the_sloping_designs_beach(sloped_faces):
    """The sloping design's face (1:1.5, its toe on the lattice), its walls drawn from the
    lattice (a staircase) and fitted to the face (`walls.sloped_faces`), 10 s at
    dx = 0.02 m: still water stays still, with no help from the guard. Beside other slopes
    and waterlines fitted walls are not all still (`still_water_matrix beaches`), which is
    why they are not the default."""
    depth = 0.30
    result = run_still(still_tank(0.02, 3.0, depth, 0.0, duration=10.0, slope=1.5,
                                  sloped_faces=sloped_faces), depth)
    print(f"1:1.5 beach, {sloped_faces}: {result}")
    assert result["speed"] < 0.02, result
    assert result["pressure"] < 0.02, result
    assert result["lost"] == 0 and result["guard"] == 0, result


@pytest.mark.slow
@pytest.mark.parametrize("slope, offset, depth", [(1.0, 0.5, 0.31), (2.0, 0.5, 0.31),
                                                  (2.0, 0.5, 0.30), (1.5, 0.5, 0.30)])
def test_still_water_beside_fitted_beaches_that_broke_up(slope, offset, depth):
    """Fitted beaches that once broke up, 4 s at dx = 0.02 m: 1:1 with the fluid packed
    8.6 % light beside the face (42 % of √(g d)); 1:2 with its top half a spacing under
    the surface and at it (58 % once light fluid was refilled, a particle lifted into the
    air; 56 %); 1:1.5 with its shoreline's top particle slid onto its neighbour (38 %).
    Still, with no help from the guard."""
    result = run_still(still_tank(0.02, 3.0, depth, offset, duration=4.0, slope=slope,
                                  sloped_faces="fitted"), depth)
    print(f"1:{slope:g} beach, offset {offset} dx, d = {depth} m, fitted: {result}")
    assert result["speed"] < 0.02, result
    assert result["pressure"] < 0.02, result
    assert result["lost"] == 0 and result["guard"] == 0, result
