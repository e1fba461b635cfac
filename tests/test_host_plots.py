"""engine.host's angle colour map, numpy line plot and protocol state table (no Blender)."""
from __future__ import annotations

import csv
import io

import numpy as np
import pytest

from engine.host import angle_legend, angle_range, angle_rgba, protocol_plot, states_csv
from engine.host.angle_colors import _VIRIDIS_SRGB
from engine.host.colormap import srgb_to_linear
from engine.host.raster_plot import UP, DOWN, draw_text, nice_ticks, tick_label


def test_angle_colours_run_from_violet_to_yellow_and_saturate():
    rgba = angle_rgba(np.array([20.0, 30.0, 120.0, 130.0]), 30.0, 120.0)
    np.testing.assert_allclose(rgba[:2, :3], np.tile(srgb_to_linear(_VIRIDIS_SRGB[0]), (2, 1)), atol=1e-6)
    np.testing.assert_allclose(rgba[2:, :3], np.tile(srgb_to_linear(_VIRIDIS_SRGB[-1]), (2, 1)), atol=1e-6)
    assert np.all(rgba[:, 3] == 1.0)
    mid = angle_rgba(np.array([75.0]), 30.0, 120.0)[0, :3]        # t = 0.5: the 5th control colour
    np.testing.assert_allclose(mid, srgb_to_linear(_VIRIDIS_SRGB[4]), atol=1e-6)
    lum = angle_rgba(np.linspace(30, 120, 50), 30.0, 120.0)[:, :3] @ [0.2126, 0.7152, 0.0722]
    assert np.all(np.diff(lum) > 0)                                # readable in grey: luminance rises


def test_a_uniform_map_gets_the_middle_colour_and_its_legend_one_stop():
    np.testing.assert_allclose(angle_rgba(np.full(3, 90.0), 90.0, 90.0)[:, :3],
                               np.tile(srgb_to_linear(_VIRIDIS_SRGB[4]), (3, 1)), atol=1e-6)
    assert angle_range(np.array([90.0, np.nan, 30.0])) == (30.0, 90.0)
    assert [a for a, _ in angle_legend(40.0, 120.0, 5)] == [40.0, 60.0, 80.0, 100.0, 120.0]
    assert len(angle_legend(90.0, 90.0)) == 1
    with pytest.raises(ValueError, match="no finite contact angles"):
        angle_range(np.array([np.nan]))


@pytest.mark.parametrize("lo, hi", [(0.5, 2.0), (30.0, 150.0), (0.001, 0.0042), (1.0, 1.0)])
def test_ticks_are_round_and_cover_the_range(lo, hi):
    t = nice_ticks(lo, hi)
    assert t[0] <= lo and t[-1] >= hi and 3 <= len(t) <= 12
    step = t[1] - t[0]
    mantissa = step / 10 ** np.floor(np.log10(step))
    assert any(abs(mantissa - m) < 1e-9 for m in (1, 2, 5, 10))
    assert float(tick_label(t[1], step)) == pytest.approx(t[1])


def test_text_is_drawn_from_the_glyphs():
    img = np.ones((9, 14, 4), dtype=np.float32)
    draw_text(img, 1, 1, "10", color=(0, 0, 0, 1), scale=1)
    ink = img[..., 0] == 0
    assert ink[1:8, 1:6].sum() == 10 and ink[1:8, 7:12].sum() == 19   # the glyphs "1" and "0"
    assert not ink[:, 6].any() and not ink[0].any() and not ink[8].any()


def test_protocol_plot_draws_both_branches_and_the_jump():
    v = np.r_[np.linspace(1, 2, 6), np.linspace(2, 1, 6)[1:]]
    angle = np.r_[np.linspace(70, 100, 6), np.linspace(95, 60, 5)]
    radius = np.r_[np.full(3, 1.0), np.linspace(1.0, 1.3, 3), np.full(5, 1.3)]
    img = protocol_plot(v, angle, radius, angle - 2, angle + 2, jumps=[1.5], width=600, height=700)
    assert img.shape == (700, 600, 4) and img.dtype == np.float32
    assert (img[..., :3].min(axis=2) > 0.99).mean() > 0.7             # mostly white ground
    red = np.all(np.abs(img - UP) < 1e-6, axis=2)
    blue = np.all(np.abs(img - DOWN) < 1e-6, axis=2)
    assert red[:350].sum() > 200 and blue[:350].sum() > 200            # both branches in the angle panel
    assert red[350:].sum() > 200 and blue[350:].sum() > 200            # and in the radius panel
    with pytest.raises(ValueError, match="one value per state"):
        protocol_plot([1, 2], [90], [1, 1])


def test_states_csv_flattens_the_statistics_and_marks_jumps():
    states = [{"volume": 1.0, "contact_angle_deg": {"mean": 80.0, "min": 79.0, "max": 81.0},
               "base_center": [0.1, -0.2], "converged": True},
              {"volume": 1.0 / 3.0, "contact_angle_deg": {"mean": 70.0, "min": 69.0, "max": 71.0},
               "base_center": [0.0, 0.0], "converged": False}]
    rows = list(csv.DictReader(io.StringIO(states_csv(states, [{"volume": 1.0 / 3.0}]))))
    assert list(rows[0]) == ["index", "volume", "contact_angle_deg_mean", "contact_angle_deg_min",
                             "contact_angle_deg_max", "base_center_0", "base_center_1", "converged", "jump"]
    assert float(rows[1]["volume"]) == 1.0 / 3.0                      # full precision
    assert [r["jump"] for r in rows] == ["0", "1"] and rows[0]["base_center_1"] == "-0.2"
    with pytest.raises(ValueError, match="no state"):
        states_csv([])
