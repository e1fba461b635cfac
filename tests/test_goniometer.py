"""Apparent angles of a drop as seen from outside: the goniometer's circle fit (Kasa) and the cap
of a given height and volume, against the spherical cap's closed forms."""
import numpy as np
import pytest

from engine.droplet import cap_from_height_and_volume, cap_from_volume_and_angle, spherical_cap
from engine.droplet.goniometer import circle_fit_angle, side_view_angles


@pytest.mark.parametrize("theta", [30.0, 90.0, 146.67, 170.0])
def test_circle_fit_of_an_arc_returns_its_angle_at_the_base(theta):
    # the circle of radius rho, centre at height -rho cos(theta), meets z = 0 at angle theta
    rho, t = 0.7, np.radians(theta)
    b = -rho * np.cos(t)
    phi = np.linspace(0.0, 0.9 * t, 50)          # from the apex down the profile (not to the base)
    r, z = rho * np.sin(phi), b + rho * np.cos(phi)
    assert circle_fit_angle(r, z) == pytest.approx(theta, abs=1e-9)


def test_side_view_of_a_cap_reads_its_angle():
    drop = spherical_cap(16, volume=1.0, contact_angle=150.0, contact_line="free")
    angles = side_view_angles(drop, (0.0, 0.0), meridians=6)
    assert angles.shape == (6,)
    assert np.all(np.abs(angles - 150.0) < 0.05), angles


@pytest.mark.parametrize("theta", [40.0, 110.0, 146.67, 175.0])
def test_cap_of_height_and_volume_inverts_the_cap_of_volume_and_angle(theta):
    cap = cap_from_volume_and_angle(1.3, np.radians(theta))
    back = cap_from_height_and_volume(cap.height, 1.3)
    assert np.degrees(back.contact_angle) == pytest.approx(theta, abs=1e-9)
    assert back.base_radius == pytest.approx(cap.base_radius, rel=1e-9)
    assert back.volume == pytest.approx(1.3, rel=1e-12)


def test_cap_taller_than_a_sphere_of_the_volume_is_refused():
    with pytest.raises(ValueError, match="height must be below"):
        cap_from_height_and_volume(2.0, 1.0)
