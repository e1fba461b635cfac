"""The substrate JSON format: painting order, validation messages, round trips, rasters."""
import json

import numpy as np
import pytest

from engine.droplet import droplet_from_dict, droplet_to_dict, spherical_cap
from engine.substrate import SubstrateError, load_substrate, substrate_from_dict, uniform_substrate
from engine.substrate.raster import read_png_grey, write_png_grey

FULL = {"young_angle": 100, "advancing_angle": 110, "receding_angle": 80, "patches": [
    {"shape": "disk", "center": [0, 0], "radius": 1, "young_angle": 30},
    {"shape": "ring", "center": [0, 0], "inner_radius": 1, "outer_radius": 1.5, "young_angle": 110},
    {"shape": "polygon", "vertices": [[3, 0], [4, 0], [4, 1]], "young_angle": 40,
     "advancing_angle": 50, "receding_angle": 20},
    {"shape": "stripes", "width": 0.4, "period": 100.0, "angle_deg": 90, "offset": -10, "young_angle": 60},
    {"shape": "checkerboard", "period": 0.5, "young_angle": 50},
    {"shape": "pillars", "side": 0.1, "pitch": 0.2, "young_angle": 120}]}


def test_round_trip_and_painting_order():
    s = substrate_from_dict({"young_angle": 100, "advancing_angle": 110, "receding_angle": 80,
                             "patches": FULL["patches"][:4]})
    again = substrate_from_dict(json.loads(json.dumps(s.to_dict())))
    assert again == s
    x = np.array([0.0, 1.2, 3.9, 2.0, 10.0, 5.0])
    y = np.array([0.0, 0.0, 0.2, 0.0, 3.0, 5.0])
    # disk, ring, polygon, background, the stripe along y at x = 10 (normal (-1, 0), offset -10)
    assert s.young_angle(x, y).tolist() == [30, 110, 40, 100, 60, 100]
    assert s.advancing_angle(x, y).tolist() == [30, 110, 50, 110, 60, 110]
    assert s.receding_angle(x, y).tolist() == [30, 110, 20, 80, 60, 80]
    # the ring painted after the disk wins on their shared circle r = 1
    assert s.young_angle(1.0, 0.0) == 110
    assert s.has_hysteresis


def test_periodic_patterns():
    s = substrate_from_dict(FULL)
    grid = substrate_from_dict({"young_angle": 100, "patches": [FULL["patches"][4]]})
    assert grid.young_angle([0.1, 0.3, 0.3, 0.6], [0.1, 0.1, 0.3, 0.1]).tolist() == [50, 100, 50, 50]
    posts = substrate_from_dict({"young_angle": 100, "patches": [{"shape": "pillars", "side": 0.1, "pitch": 0.2,
                                                                  "young_angle": 120}]})
    assert posts.young_angle([0.04, 0.06, 0.41, 0.2], [0.0, 0.0, 0.39, 0.1]).tolist() == [120, 100, 120, 100]
    assert s.young_angle(0.0, 0.0) == 120  # the pillars are painted last


@pytest.mark.parametrize("patch, message", [
    ({"shape": "disk", "radius": -1, "young_angle": 30}, "patches[2].radius must be > 0, got -1"),
    ({"shape": "disk", "radius": 1}, "patches[2].young_angle is required"),
    ({"shape": "blob"}, "patches[2].shape must be one of"),
    ({"shape": "ring", "inner_radius": 2, "outer_radius": 1, "young_angle": 3}, "patches[2].outer_radius must be >"),
    ({"shape": "polygon", "vertices": [[0, 0], [1, 1]], "young_angle": 3}, "patches[2].vertices must be a list"),
    ({"shape": "stripes", "width": 2, "period": 1, "young_angle": 3}, "patches[2].width must be < period"),
    ({"shape": "pillars", "side": 0.1, "pitch": 0.2, "young_angle": 181}, "patches[2].young_angle must lie in [1, 180]"),
    ({"shape": "disk", "radius": 1, "young_angle": 30, "receding_angle": 40}, "patches[2].angles must satisfy"),
    ({"shape": "disk", "radius": 1, "young_angle": 30, "colour": 1}, "patches[2].colour is not a key"),
    ({"shape": "raster", "file": "nope.png", "extent": [0, 1, 0, 1], "min_angle": 10, "max_angle": 20},
     "patches[2].file: cannot read"),
])
def test_errors_name_the_key_path(patch, message):
    d = {"young_angle": 100, "patches": [FULL["patches"][0], FULL["patches"][1], patch]}
    with pytest.raises(SubstrateError) as err:
        substrate_from_dict(d)
    assert str(err.value).startswith(message), str(err.value)


def test_defaults_fill_only_what_the_file_leaves_out(tmp_path):
    f = tmp_path / "s.json"
    f.write_text(json.dumps({"patches": [], "advancing_angle": 120}))
    s = load_substrate(str(f), defaults={"young_angle": 90, "advancing_angle": 100, "receding_angle": 60})
    assert (s.background.young, s.background.advancing, s.background.receding) == (90, 120, 60)
    with pytest.raises(SubstrateError, match="young_angle is required"):
        load_substrate(str(f))
    f.write_text("{not json")
    with pytest.raises(SubstrateError, match="not valid JSON"):
        load_substrate(str(f))


def test_uniform_substrate():
    s = uniform_substrate(75, 100, 50)
    assert s.uniform and s.has_hysteresis
    assert s.advancing_angle(np.zeros(3), np.zeros(3)).tolist() == [100] * 3
    assert not uniform_substrate(75).has_hysteresis


def test_png_reader_and_raster(tmp_path):
    """The numpy PNG reader against matplotlib's (a test-only peer), on a written and a
    matplotlib-written RGB image with every filter type matplotlib's writer chooses."""
    mpl = pytest.importorskip("matplotlib.image")
    rng = np.random.default_rng(3)
    grey = rng.random((7, 9))
    write_png_grey(str(tmp_path / "g.png"), grey)
    assert np.allclose(read_png_grey((tmp_path / "g.png").read_bytes()), np.round(grey * 255) / 255)
    rgb = np.clip(np.add.outer(np.linspace(0, 1, 20), np.linspace(0, 1, 30))[..., None] * [0.3, 0.5, 0.4], 0, 1)
    mpl.imsave(str(tmp_path / "c.png"), rgb)
    ref = mpl.imread(str(tmp_path / "c.png"))[..., :3].mean(axis=2)
    assert np.allclose(read_png_grey((tmp_path / "c.png").read_bytes()), ref, atol=1e-12)
    (tmp_path / "m.json").write_text(json.dumps({"young_angle": 90, "patches": [
        {"shape": "raster", "file": "g.png", "extent": [0, 9, 0, 7], "min_angle": 20, "max_angle": 120}]}))
    s = load_substrate(str(tmp_path / "m.json"))
    # pixel (row 0, column 0) has its centre at (0.5, 6.5): grey level there maps linearly to the angle
    g00 = np.round(grey[0, 0] * 255) / 255
    assert s.young_angle(0.5, 6.5) == pytest.approx(20 + 100 * g00)
    assert s.young_angle(10.0, 3.0) == 90
    assert substrate_from_dict(s.to_dict()) == s


def test_state_json_carries_the_substrate():
    s = substrate_from_dict(FULL)
    drop = spherical_cap(8, volume=1.0, contact_line="free").with_physics(substrate=s)
    back = droplet_from_dict(json.loads(json.dumps(droplet_to_dict(drop))))
    assert back.physics.substrate == s
    data = droplet_to_dict(drop)
    data["substrate"]["patches"][0]["radius"] = 0
    with pytest.raises(ValueError, match=r"state: substrate.patches\[0\].radius must be > 0"):
        droplet_from_dict(data)
