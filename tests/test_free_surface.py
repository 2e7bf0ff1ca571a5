"""Free-surface detection at a wall's waterline: wall particles in the air do not fill the
kernel support of the fluid beside them."""

import numpy as np

from isph import free_surface, operators
from isph.neighbours import kernel_pairs

DX = 0.02
H = 1.2 * DX


def waterline(drop=0.0):
    """Three wall columns (x = −0.05, −0.03, −0.01, up to z = 0.39) beside a fluid lattice
    (x = 0.01 … 0.39, z = 0.01 … 0.27, lowered by ``drop``): the top fluid row at
    z = 0.27 − drop."""
    zw = np.arange(0.01, 0.40, DX)
    wx, wz = np.meshgrid([-0.05, -0.03, -0.01], zw)
    fx, fz = np.meshgrid(np.arange(0.01, 0.40, DX), np.arange(0.01, 0.28, DX) - drop)
    x = np.concatenate([wx.ravel(), fx.ravel()])
    z = np.concatenate([wz.ravel(), fz.ravel()])
    fluid = np.concatenate([np.zeros(wx.size, bool), np.ones(fx.size, bool)])
    nz = np.zeros(x.size)
    pairs = kernel_pairs(x, z, np.ones(x.size, bool), 2 * H, H)
    return x, z, fluid, nz, pairs


def test_walls_above_the_water_beside_them_are_dry():
    x, z, fluid, nz, pairs = waterline()
    start, index = pairs.start, pairs.index
    dry = free_surface.dry_walls(~fluid, fluid, z, nz, start, index, 0.5 * DX)
    front = ~fluid & np.isclose(x, -0.01)
    # level with the top fluid row (0.27) and below: wet; above: dry
    assert not np.any(dry[front & (z < 0.28)])
    assert np.all(dry[front & (z > 0.28)])
    assert not np.any(dry[fluid])
    # a face that looks down (the underside of a deck) is never dry
    down = nz.copy()
    down[~fluid] = -1.0
    assert not np.any(free_surface.dry_walls(~fluid, fluid, z, down, start, index, 0.5 * DX))


def test_the_fluid_at_the_waterline_is_on_the_free_surface():
    """The water 0.4 dx below the level of a wall particle (it falls and rises past the
    wall's lattice as a wave runs up and down): counting the wall particles above it,
    the corner particle read ∇·r = 1.52, interior, and got a pressure from the PPE at the
    surface, which shot it up the wall."""
    drop = 0.4 * DX
    x, z, fluid, nz, pairs = waterline(drop)
    dry = free_surface.dry_walls(~fluid, fluid, z, nz, pairs.start, pairs.index, 0.5 * DX)
    counted = operators.position_divergence(x, z, pairs, DX * DX, fluid, dry)
    everyone = operators.position_divergence(x, z, pairs, DX * DX, fluid,
                                             np.zeros(x.size, bool))
    corner = int(np.flatnonzero(fluid & np.isclose(x, 0.01) & np.isclose(z, 0.27 - drop))[0])
    below = int(np.flatnonzero(fluid & np.isclose(x, 0.01) & np.isclose(z, 0.15 - drop))[0])
    # the dry walls above it filled the corner particle's support: it read as interior
    assert everyone[corner] > 1.5
    # without them it is a surface particle (1.41; the top row away from the wall: 1.28)
    assert counted[corner] < 1.45
    # below the waterline the wall still counts: the fluid beside it stays interior
    assert counted[below] > 1.9


def test_a_waterline_is_on_a_wall_that_stands_not_on_a_bed():
    """Wall particles level with a free-surface fluid particle beside them are atmospheric
    at a vertical wall's waterline; a bed (normal up) under a film of one row of fluid,
    whose particles rest on it and sink a little, has no waterline: it stays wet."""
    # a vertical wall: the column of the waterline example, normals horizontal
    x, z, fluid, nz, pairs = waterline()
    free = fluid & np.isclose(z, 0.27)  # the top row is the surface
    at = free_surface.walls_at_surface_level(~fluid, free, z, nz, pairs.start, pairs.index,
                                             free_surface.WATERLINE_TOLERANCE * DX)
    front = ~fluid & np.isclose(x, -0.01)
    # level with the surface row (0.27) and a spacing above, within its kernel's reach;
    # the wall beside the second row (0.25) and below stays wet
    assert np.all(at[front & (z > 0.26) & (z < 0.30)]) and not np.any(at[front & (z < 0.26)])
    # the surface row risen by 0.6 dx, off the lattice: the wall at its old level, now
    # 0.6 dx below it, is at the waterline (with half a spacing it was wet), the one a
    # spacing lower is not
    risen = free_surface.walls_at_surface_level(~fluid, free, np.where(free, z + 0.6 * DX, z),
                                                nz, pairs.start, pairs.index,
                                                free_surface.WATERLINE_TOLERANCE * DX)
    assert np.all(risen[front & (z > 0.26) & (z < 0.30)])
    assert not np.any(risen[front & (z < 0.26)])
    # a bed: three layers under a film, the film sunk to the bed's face (z = 0)
    bx, bz = np.meshgrid(np.arange(0.0, 0.4, DX), [-0.05, -0.03, -0.01])
    fx = np.arange(0.0, 0.4, DX)
    x = np.concatenate([bx.ravel(), fx])
    z = np.concatenate([bz.ravel(), np.zeros(fx.size)])
    fluid = np.concatenate([np.zeros(bx.size, bool), np.ones(fx.size, bool)])
    pairs = kernel_pairs(x, z, np.ones(x.size, bool), 2 * H, H)
    up = np.where(fluid, 0.0, 1.0)
    bed = free_surface.walls_at_surface_level(~fluid, fluid, z, up, pairs.start,
                                              pairs.index,
                                              free_surface.WATERLINE_TOLERANCE * DX)
    assert not np.any(bed)
    # the same layers taken for a wall that stands (normals sideways) would be atmospheric
    side = free_surface.walls_at_surface_level(~fluid, fluid, z, np.zeros(x.size),
                                               pairs.start, pairs.index,
                                               free_surface.WATERLINE_TOLERANCE * DX)
    assert np.all(side[~fluid & np.isclose(z, -0.01)])


def test_negative_pressures_next_to_the_surface_are_set_to_zero_where_the_scene_asks():
    """`free_surface.clip_negative_pressure`. A still tank whose top rows are stretched
    upwards (w growing with height, ∇·u = 5 1/s in the top 0.06 m): the step's solve
    answers the expansion with negative pressures there. With the option every one of
    them is zero after the step and no other fluid pressure differs by a bit; without it
    they stay negative. (The walls' back layers follow their front particles.)"""
    from isph import scene as scene_mod
    from isph.particles import FLUID
    from isph.simulation import Simulation
    from tests.conftest import tank

    def stepped(clip):
        d = tank(width=0.3, depth=0.12, dx=0.02, duration=0.01,
                 free_surface={"clip_negative_pressure": clip})
        sim = Simulation(scene_mod.from_dict(d), progress=False)
        P = sim.particles
        top = (P.kind == FLUID) & (P.z > 0.06)
        P.w[top] = 5.0 * (P.z[top] - 0.06)
        sim.advance(0.001)
        return sim.particles.p[sim.particles.kind == FLUID].copy()

    kept, clipped = stepped(False), stepped(True)
    changed = kept != clipped
    assert changed.sum() >= 5, changed.sum()
    assert np.all(kept[changed] < 0.0) and np.all(clipped[changed] == 0.0)
    assert clipped.min() >= kept.min() and kept.min() < -10.0, kept.min()
