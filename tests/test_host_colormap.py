"""engine.host.colormap and engine.host.history against independent references: Moreland's
published cool-warm end colours, the sRGB standard, closed-form principal curvatures, and the csv
module reading the history back."""
import csv
import io

import numpy as np
import pytest

from engine.host import curvature_colors, diverging_rgba, history_csv, legend_for, principal_curvatures
from engine.host.colormap import srgb_to_linear

# Moreland (2009), Table: cool-warm end points and midpoint in 8-bit sRGB
BLUE_8BIT = np.array([59, 76, 192]) / 255
RED_8BIT = np.array([180, 4, 38]) / 255
WHITE_8BIT = np.array([221, 221, 221]) / 255


def linear_to_srgb(c):
    c = np.asarray(c, dtype=float)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)


def test_srgb_transfer_matches_the_standard_at_known_points():
    # IEC 61966-2-1: 0.5 sRGB -> 0.21404 linear, 0.04045 is the knee (-> 0.0031308)
    np.testing.assert_allclose(srgb_to_linear([0.0, 0.04045, 0.5, 1.0]), [0.0, 0.0031308, 0.2140411, 1.0],
                               atol=2e-7)


def test_ends_and_centre_are_moreland_colours():
    rgba = diverging_rgba(np.array([-2.0, 1.0, 3.0]), low=-2.0, center=1.0, high=3.0)
    assert rgba.dtype == np.float32 and rgba.shape == (3, 4)
    np.testing.assert_allclose(rgba[:, 3], 1.0)
    srgb = linear_to_srgb(rgba[:, :3])
    np.testing.assert_allclose(srgb[0], BLUE_8BIT, atol=3 / 255)
    np.testing.assert_allclose(srgb[1], WHITE_8BIT, atol=3 / 255)
    np.testing.assert_allclose(srgb[2], RED_8BIT, atol=3 / 255)


def test_two_slope_normalisation_puts_the_mean_at_the_neutral_colour():
    # lopsided range: the centre is neutral, half-way on each side is half-way along each half of the map
    low, center, high = 0.0, 0.2, 1.0
    rgba = diverging_rgba(np.array([0.1, 0.2, 0.6]), low, center, high)
    ref = diverging_rgba(np.array([0.25, 0.5, 0.75]), 0.0, 0.5, 1.0)
    np.testing.assert_allclose(rgba, ref, atol=1e-6)


def test_tabulated_map_is_the_exact_map_to_4e6():
    """diverging_rgba interpolates a table of 1024 intervals in linear RGB; the exact map interpolates
    Moreland's nine sRGB control colours and converts each value. They agree to 4e-6 everywhere
    (measured 3.1e-6, a thousandth of an 8-bit step) and to float32 rounding at the control colours."""
    from engine.host.colormap import _COOL_WARM_SRGB as control
    t = np.linspace(0.0, 1.0, 100001)
    x = t * 8
    i = np.minimum(x.astype(int), 7)
    f = (x - i)[:, None]
    exact = srgb_to_linear((1 - f) * control[i] + f * control[i + 1])
    rgba = diverging_rgba(t, 0.0, 0.5, 1.0)
    assert np.abs(rgba[:, :3] - exact).max() < 4e-6
    nodes = np.arange(9) * 12500  # t = k / 8
    np.testing.assert_allclose(rgba[nodes, :3], srgb_to_linear(control), rtol=0, atol=1e-7)
    np.testing.assert_array_equal(rgba[:, 3], 1.0)


@pytest.mark.parametrize("low, center, high, values, t", [
    (0.0, 0.0, 1.0, [-1.0, -1e-300, 0.0, 0.5, 2.0], [0.0, 0.0, 0.5, 0.75, 1.0]),   # no lower half
    (0.0, 1.0, 1.0, [-1.0, 0.5, 1.0, 1.0 + 1e-12, 3.0], [0.0, 0.25, 0.5, 1.0, 1.0]),  # no upper half
    (0.0, 0.5, 1.0, [np.nan, np.inf, -np.inf], [0.5, 1.0, 0.0]),
])
def test_empty_half_saturates_and_non_finite_values_are_placed(low, center, high, values, t):
    """A fixed range with the mean clamped to one end has an empty half: every value beyond the mean
    on that side saturates; NaN is neutral, +-inf the ends."""
    np.testing.assert_allclose(diverging_rgba(np.array(values), low, center, high),
                               diverging_rgba(np.array(t), 0.0, 0.5, 1.0), rtol=0, atol=1e-7)


def test_lightness_rises_to_the_mean_and_falls_after_it():
    # a diverging map's defining property: luminance (Rec. 709 weights on linear RGB) peaks at the centre
    v = np.linspace(-1, 1, 201)
    rgba = diverging_rgba(v, -1.0, 0.0, 1.0).astype(float)
    luminance = rgba[:, :3] @ np.array([0.2126, 0.7152, 0.0722])
    assert np.all(np.diff(luminance[:101]) > 0) and np.all(np.diff(luminance[100:]) < 0)
    assert rgba[0, 2] > rgba[0, 0] and rgba[-1, 0] > rgba[-1, 2]  # blue end, red end


def test_auto_legend_spans_the_2nd_to_98th_percentile_around_the_mean():
    rng = np.random.default_rng(3)
    v = rng.normal(1.0, 0.01, 501)
    v[:3] = [5.0, -4.0, 7.0]  # spikes do not stretch the range
    colors, legend = curvature_colors(v, "mean", "auto")
    s = np.sort(v)
    # numpy's default percentile: linear between order statistics at rank p/100 (n - 1)
    rank_lo, rank_hi = 0.02 * 500, 0.98 * 500
    def at(rank):
        k = int(rank)
        return s[k] + (rank % 1) * (s[k + 1] - s[k])
    assert legend.low == pytest.approx(at(rank_lo))
    assert legend.high == pytest.approx(at(rank_hi))
    assert legend.center == pytest.approx(v.mean(), rel=1e-15)
    assert legend.low < v.mean() < legend.high < 1.1
    np.testing.assert_allclose(colors[:3], legend.colors[[2, 0, 2]], atol=1e-7)  # spikes saturate
    inside = (v > legend.low) & (v < legend.high)
    assert inside.mean() == pytest.approx(0.96, abs=0.01)


def test_auto_range_is_at_least_a_thousandth_of_the_mean_each_side():
    v = 2.0 + 1e-6 * np.sin(np.linspace(0, 20, 400))   # a relaxed droplet's ripple
    colors, legend = curvature_colors(v)
    assert legend.low == pytest.approx(v.mean() - 2e-3) and legend.high == pytest.approx(v.mean() + 2e-3)
    np.testing.assert_allclose(colors, np.broadcast_to(legend.colors[1], colors.shape), atol=2e-3)


def test_fixed_range_saturates_outside():
    colors, legend = curvature_colors(np.array([-5.0, 0.5, 7.0]), "gaussian", "fixed", (0.0, 1.0))
    assert (legend.low, legend.high) == (0.0, 1.0)
    np.testing.assert_allclose(colors[0], legend.colors[0], atol=1e-7)
    np.testing.assert_allclose(colors[2], legend.colors[2], atol=1e-7)


def test_constant_field_is_neutral_not_amplified_noise():
    v = 1.0 + np.array([0.0, 1e-14, -1e-14])
    colors, legend = curvature_colors(v)
    np.testing.assert_allclose(colors, np.repeat(colors[:1], 3, axis=0), atol=1e-7)
    np.testing.assert_allclose(colors[0], legend.colors[1], atol=1e-7)


@pytest.mark.parametrize("kwargs, match", [
    ({"kind": "twist"}, "curvature kind"),
    ({"mode": "log"}, "range mode"),
    ({"mode": "fixed", "fixed": (1.0, 0.0)}, "fixed range"),
    ({"mode": "fixed", "fixed": None}, "fixed range"),
])
def test_bad_legend_input_names_the_parameter(kwargs, match):
    with pytest.raises(ValueError, match=match):
        legend_for(np.array([1.0, 2.0]), **kwargs)


def test_no_finite_values_is_an_error():
    with pytest.raises(ValueError, match="values"):
        legend_for(np.array([np.nan, np.inf]))


def test_principal_curvatures_closed_forms():
    R = 2.0
    k1, k2 = principal_curvatures(np.array([1 / R, 1 / (2 * R), 0.0]), np.array([1 / R ** 2, 0.0, -1.0]))
    np.testing.assert_allclose(k1, [1 / R, 1 / R, 1.0])   # sphere, cylinder, saddle z = xy at 0
    np.testing.assert_allclose(k2, [1 / R, 0.0, -1.0])


def test_history_csv_round_trips_every_float():
    rng = np.random.default_rng(0)
    rows = [dict(step=i + 1, energy=float(rng.random()), volume=float(rng.random()),
                 volume_rel_error=float(rng.normal() * 1e-15), contact_angle_deg=float(90 + rng.normal()),
                 residual=float(rng.random() * 1e-3), wall_s=float(rng.random())) for i in range(5)]
    back = list(csv.DictReader(io.StringIO(history_csv(rows))))
    assert [int(r["step"]) for r in back] == [1, 2, 3, 4, 5]
    for row, ref in zip(back, rows):
        for key in ("energy", "volume", "volume_rel_error", "contact_angle_deg", "residual", "wall_s"):
            assert float(row[key]) == ref[key]


def test_history_csv_rejects_incomplete_records():
    with pytest.raises(ValueError, match="history: record lacks"):
        history_csv([{"step": 1, "energy": 1.0}])
