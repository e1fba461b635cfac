"""The Run panel's text in a narrow sidebar: messages wrap to its width, the progress line speaks of
the tolerance (not "Step 8 of at most 100000 (0 %)"), angles show in the scene's rotation unit.
Drawn into a recording stand-in for UILayout (panels need a window to draw for real; the
real-window test and docs/images/panel.png show them)."""
from __future__ import annotations

import importlib
import math
from types import SimpleNamespace

import pytest

pytestmark = pytest.mark.bpy


class Layout:
    """Records labels (text, icon) and progress bars; every container is itself."""

    def __init__(self):
        self.labels, self.bars = [], []

    def column(self, **_):
        return self

    row = box = column

    def label(self, text="", icon="NONE", **_):
        self.labels.append((text, icon))

    def progress(self, factor=0.0, type="BAR", text=""):
        self.bars.append((factor, text))


def context(width_px: int, rotation: str = "DEGREES"):
    return SimpleNamespace(region=SimpleNamespace(width=width_px),
                           preferences=SimpleNamespace(system=SimpleNamespace(ui_scale=1.0)),
                           scene=SimpleNamespace(unit_settings=SimpleNamespace(system_rotation=rotation)))


@pytest.fixture
def panel(addon):
    return importlib.import_module(f"{addon.__name__}.droplet_addon.panel")


def test_a_long_message_wraps_to_the_sidebar_width(panel):
    layout = Layout()
    message = "converged: residual 7.9e-08 < tol 1e-07"
    panel.wrapped_label(layout, context(200), message, icon="CHECKMARK")
    lines = [text for text, _ in layout.labels]
    assert " ".join(lines) == message and len(lines) >= 2
    assert max(map(len, lines)) * panel._CHAR_PX <= 200 - 70   # each line fits beside the icon
    assert layout.labels[0][1] == "CHECKMARK" and all(icon == "BLANK1" for _, icon in layout.labels[1:])
    wide = Layout()
    panel.wrapped_label(wide, context(800), message)
    assert [text for text, _ in wide.labels] == [message]


def test_progress_speaks_of_the_tolerance(panel, addon):
    host = importlib.import_module(f"{addon.__name__}.engine.host")
    history = [SimpleNamespace(residual=r) for r in (1e-1, 1e-2, 1e-4)]
    stepper = SimpleNamespace(done=False, steps=3, max_steps=100000, tol=1e-7, history=history)
    session = host.RelaxSession(stepper, show=lambda d: None, capture=lambda: None, restore=lambda s: None)
    layout = Layout()
    panel.DROPLET_PT_run.draw_progress(layout, context(200), session)
    assert layout.bars == [(pytest.approx(0.5), "Step 3: 50 %")]   # 1e-1 -> 1e-4 of the way to 1e-7
    assert ("Residual 1.0e-04 \u2192 1e-07", "NONE") in layout.labels
    assert all(len(text) * panel._CHAR_PX <= 200 for text, _ in layout.labels)


def test_the_contact_angle_shows_in_the_scenes_rotation_unit(panel):
    assert panel.angle_text(context(200), math.radians(115.364)) == "115.364\u00b0"
    assert panel.angle_text(context(200, "RADIANS"), 2.0) == "2.00000 rad"
