"""A sequential colour map for contact angles (a substrate's wettability map), with its legend.

Viridis (van der Walt and Smith, matplotlib's default since 2.0: perceptually uniform, readable by
colour-blind viewers and in grey), sampled at nine control colours in sRGB and interpolated
linearly between them: dark blue-violet at the smallest angle of the range (most wettable),
yellow at the largest (most repellent). Colours are linear RGB (what Blender's FLOAT_COLOR
attributes store) with alpha 1; angles outside the range saturate; a range of zero width gives
the middle colour everywhere.
"""
from __future__ import annotations

import numpy as np

from .colormap import srgb_to_linear

# Viridis, sRGB in [0, 1], at t = 0, 1/8, ..., 1.
_VIRIDIS_SRGB = np.array([
    [0.267, 0.005, 0.329],
    [0.275, 0.194, 0.496],
    [0.213, 0.359, 0.552],
    [0.154, 0.498, 0.558],
    [0.128, 0.567, 0.551],
    [0.135, 0.659, 0.518],
    [0.267, 0.749, 0.441],
    [0.478, 0.821, 0.318],
    [0.993, 0.906, 0.144],
])


def angle_fraction(angles_deg: np.ndarray, low: float, high: float) -> np.ndarray:
    """Where each angle sits in [low, high] as t in [0, 1] (clipped; 0.5 for a zero-width range)."""
    a = np.asarray(angles_deg, dtype=float).ravel()
    if not high - low > 1e-12:
        return np.full(a.shape, 0.5)
    return np.clip((a - low) / (high - low), 0.0, 1.0)


def angle_rgba(angles_deg: np.ndarray, low: float, high: float) -> np.ndarray:
    """Linear RGBA float32 (N, 4) of contact angles in degrees: ``low`` -> violet, ``high`` -> yellow."""
    t = angle_fraction(angles_deg, low, high)
    x = t * (len(_VIRIDIS_SRGB) - 1)
    i = np.minimum(x.astype(np.intp), len(_VIRIDIS_SRGB) - 2)
    f = (x - i)[:, None]
    rgba = np.ones((t.size, 4), dtype=np.float32)
    rgba[:, :3] = srgb_to_linear((1 - f) * _VIRIDIS_SRGB[i] + f * _VIRIDIS_SRGB[i + 1])
    return rgba


def angle_range(angles_deg: np.ndarray) -> tuple[float, float]:
    """The legend's range: the smallest and largest angle shown (degrees)."""
    a = np.asarray(angles_deg, dtype=float).ravel()
    a = a[np.isfinite(a)]
    if a.size == 0:
        raise ValueError("angles: no finite contact angles to colour")
    return float(a.min()), float(a.max())


def angle_legend(low: float, high: float, count: int = 5) -> list[tuple[float, tuple[float, ...]]]:
    """``count`` evenly spaced (angle in degrees, linear RGBA) pairs from ``low`` to ``high``."""
    angles = np.linspace(low, high, max(2, count)) if high > low else np.array([low])
    return [(float(a), tuple(float(c) for c in rgba)) for a, rgba in zip(angles, angle_rgba(angles, low, high))]
