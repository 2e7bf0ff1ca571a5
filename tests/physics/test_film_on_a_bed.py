"""A film of water on a bed, held by the pressure, not by the wall guard: at rest on the
lattice it stays half a spacing above the bed's face (the guard's plane), and falling on
it at 0.3 m/s it is stopped above that plane, at both spacings of the presets. Faster
landings are not held by the pressure at dx = 0.01 m (1 m/s reaches the guard); the
collisions with walls that the designs declare stop them in front of the face. A film is
not put back to half a spacing once it has sunk (`tests/validation/film.py`;
docs/validation.md, the crest's film)."""

import pytest

from tests.validation.film import land


@pytest.mark.parametrize("dx", [0.02, 0.01])
def test_a_film_at_rest_stays_on_the_lattice(dx):
    after, end, guard, fastest = land(dx, 1, 0.5, 0.0, duration=0.5)
    assert abs(end - 0.5) < 1e-3, end
    assert guard == 0 and fastest < 1e-4, (guard, fastest)


@pytest.mark.parametrize("dx", [0.02, 0.01])
def test_a_film_falling_at_0_3_m_per_s_is_stopped_by_the_pressure(dx):
    """Two rows falling at 0.3 m/s: the pressure stops them within a few steps; they sink
    about 1.4 mm (0.07 dx at 0.02 m, 0.14 dx at 0.01 m) and come to rest, clear of the
    guard's plane."""
    after, end, guard, fastest = land(dx, 2, 0.5, 0.3, duration=0.5)
    print(f"dx {dx}: lowest row {after:.3f} dx after landing, {end:.3f} dx at 0.5 s, "
          f"guard {guard}, fastest {fastest:.2g} m/s")
    assert 0.3 < end < 0.5 and guard == 0, (end, guard)
    assert fastest < 0.01, fastest


def test_a_film_landing_at_1_m_per_s_is_stopped_before_the_face_by_the_wall_collisions():
    """One row falling at 1 m/s at dx = 0.01 m: the wall's pressure alone stops it only
    after about w × 5 ms, 0.5 dx, on the guard's plane, which then acts; with
    `free_surface.wall_collision_distance: 0.5` (as the designs declare) it stops within
    the half spacing in front of the face, and the guard never acts."""
    after, end, guard, fastest = land(0.01, 1, 0.5, 1.0, duration=0.3)
    assert after < 0.05 and guard > 0, (after, guard)
    after, end, guard, fastest = land(0.01, 1, 0.5, 1.0, duration=0.3, wall_collision=0.5)
    print(f"lowest row {after:.3f} dx after landing, {end:.3f} dx at 0.3 s, guard {guard}")
    assert 0.3 < after < 0.5 and 0.3 < end < 0.5 and guard == 0, (after, end, guard)
    assert fastest < 0.1, fastest
