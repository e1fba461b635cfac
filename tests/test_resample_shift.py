"""Where a resampling's new control points came from (``resample(..., shift=True)``): a field given
as a smooth function of the old control points' positions, carried through the shift, must match
the same function at the new control points (a closed form, no solver involved)."""
import numpy as np

from engine.droplet.model import Droplet, Physics
from engine.droplet.resample import resample
from engine.droplet.resample_shift import greville
from engine.grids import polar_angles, spherical_cap_polar_grid


def _field(P):
    """A smooth function of position on the hemisphere (k = 1 field, shape (1, m, n))."""
    x, y, z = np.moveaxis(P, -1, 0)
    return (np.cos(np.arctan2(y, x)) * np.hypot(x, y) + 0.5 * np.sin(2 * np.arctan2(y, x)) * np.hypot(x, y) ** 2
            + z)[None]


def _skewed(m=20, n=20):
    target, phi = polar_angles(m, n)
    turn = phi + 0.2 * (2 * np.pi / n) * np.sin(2 * phi)  # uneven azimuth steps, and skewed meridians
    return _drifted(m, n, s=target ** 1.05, phi=turn)


def _drifted(m, n, s, phi):
    """A hemisphere whose points drifted to (s, phi) on a lofting made for the target grid (as a
    solver's state between resamplings: its points move, its parameters and knots stay)."""
    target, phi0 = polar_angles(m, n)
    drop = Droplet(spherical_cap_polar_grid(m, n, 1.0, np.pi / 2, s=target, phi=phi0), "polar", 3,
                   Physics(volume=2 * np.pi / 3, contact_line="free"))
    return drop._moved(spherical_cap_polar_grid(m, n, 1.0, np.pi / 2, s=s, phi=phi))


def test_greville_abscissae_of_a_clamped_cubic():
    knots = np.array([0, 0, 0, 0, 0.25, 0.5, 0.75, 1, 1, 1, 1.0])
    np.testing.assert_allclose(greville(knots, 3, 7), [0, 1 / 12, 0.25, 0.5, 0.75, 11 / 12, 1])


def test_carried_field_matches_the_field_at_the_new_control_points():
    drop = _skewed()
    new, shift = resample(drop, shift=True)
    assert shift is not None  # small drifts, as between a solver's resamplings: the lofting is kept
    old_f, new_f = _field(drop.control_points), _field(new.control_points)
    carried = shift.carry(old_f)
    scale = np.ptp(old_f)
    unmoved = np.abs(old_f - new_f)[:, 2:].max()  # the point numbers alone: what identity would carry
    error = np.abs(carried - new_f)[:, 2:].max()  # rows 0 and 1 hold the apex plane's shared unknowns
    assert unmoved > 0.02 * scale  # the resampling really moved the points
    assert error < 0.3 * unmoved and error < 0.02 * scale  # linear interpolation: a quarter of it


def test_a_mirror_symmetric_grid_is_carried_symmetrically():
    """A drop symmetric about the x axis (data column j mirrors column -j): the shift of the control
    points must be mirror symmetric too (control point b mirrors the one at the mirrored place)."""
    m = n = 16
    target, phi = polar_angles(m, n)
    turn = phi + 0.2 * (2 * np.pi / n) * np.sin(phi) ** 3  # odd in phi: the grid is mirror symmetric
    drop = _drifted(m, n, s=target ** 1.05, phi=turn)
    new, shift = resample(drop, shift=True)
    assert shift is not None
    y = drop.control_points[..., 1][None]
    carried_y = shift.carry(y)
    np.testing.assert_allclose(carried_y, new.control_points[..., 1][None], atol=0.2 * np.abs(y).max())
    P = new.control_points[-1]  # control point b's mirror: the one at (x, -y)
    mb = np.argmin(np.hypot(P[:, None, 0] - P[None, :, 0], P[:, None, 1] + P[None, :, 1]), axis=1)
    np.testing.assert_allclose(carried_y[0][2:], -carried_y[0][2:, mb], atol=1e-10)
