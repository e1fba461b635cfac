"""A diverging colour map for curvature: blue below the mean, white at the mean, red above.

The map is Moreland's "cool to warm" (Kenneth Moreland, Diverging Color Maps for Scientific
Visualization, 2009), sampled at nine control colours in sRGB and interpolated linearly between
them. It is normalised in two halves (like a two-slope norm): the low end of the range maps to
full blue, the mean to the neutral middle, the high end to full red, so the mean is always the
neutral colour even when the range is lopsided. Colours are returned in linear RGB (what
Blender's FLOAT_COLOR attributes store), with alpha 1. The map is tabulated in linear RGB at 1024
intervals and interpolated linearly (within 4e-6 of the exact map, a thousandth of an 8-bit step):
every display update colours each vertex, and the sRGB transfer function's power was most of that
cost.

Range: "auto" spans the field's 2nd to 98th percentile (a few spikes, typically at the contact
line of a perturbed droplet, would otherwise wash the rest of the surface out to white), but at
least +-0.1 % of the mean, so that a relaxed droplet's residual ripple (1e-4 of its curvature)
is not blown up into stripes; "fixed" uses the given (low, high), for zooming in further. Values
outside the range saturate. A field that is constant (a perfect
sphere's mean curvature) gets the neutral colour everywhere instead of amplified rounding noise.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

COLOR_KINDS = ("mean", "gaussian", "k1", "k2")
RANGE_MODES = ("auto", "fixed")

# Moreland cool-warm, sRGB in [0, 1], at t = 0, 1/8, ..., 1.
_COOL_WARM_SRGB = np.array([
    [0.230, 0.299, 0.754],
    [0.347, 0.463, 0.887],
    [0.484, 0.619, 0.973],
    [0.629, 0.740, 0.999],
    [0.865, 0.865, 0.865],
    [0.960, 0.721, 0.604],
    [0.957, 0.604, 0.482],
    [0.887, 0.441, 0.337],
    [0.706, 0.016, 0.150],
])
AUTO_PERCENTILES = (2.0, 98.0)
AUTO_MIN_HALF_WIDTH = 1e-3  # relative to |mean|: an automatic range never zooms in further than +-0.1 %
_RELATIVE_FLAT = 1e-9  # a range narrower than this times the field's magnitude counts as constant


@dataclass(frozen=True)
class ColorLegend:
    """What a legend shows: the curvature kind and the values mapped to blue, neutral and red."""
    kind: str
    low: float
    center: float
    high: float

    @property
    def colors(self) -> np.ndarray:
        """Linear RGBA (3, 4) of the low, centre and high ends."""
        return diverging_rgba(np.array([self.low, self.center, self.high]), self.low, self.center, self.high)


def srgb_to_linear(c: np.ndarray) -> np.ndarray:
    """The sRGB transfer function inverted (IEC 61966-2-1)."""
    c = np.asarray(c, dtype=float)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def _check_kind(kind: str) -> str:
    if kind not in COLOR_KINDS:
        raise ValueError(f"curvature kind must be one of {', '.join(COLOR_KINDS)}, got {kind!r}")
    return kind


def legend_for(values: np.ndarray, kind: str = "mean", mode: str = "auto",
               fixed: tuple[float, float] | None = None) -> ColorLegend:
    """The legend of ``values``: centre = their mean; low/high = their 2nd/98th percentiles ("auto",
    widened to at least +-0.1 % of the mean) or ``fixed`` (the mean clamped into it)."""
    _check_kind(kind)
    v = np.asarray(values, dtype=float).ravel()
    v = v[np.isfinite(v)]
    if v.size == 0:
        raise ValueError("values: no finite curvature values to colour")
    center = float(v.mean())
    if mode == "auto":
        low, high = (float(x) for x in np.percentile(v, AUTO_PERCENTILES))
        floor = AUTO_MIN_HALF_WIDTH * abs(center)
        low, high = min(low, center - floor), max(high, center + floor)
    elif mode == "fixed":
        if fixed is None or len(fixed) != 2 or not all(np.isfinite(fixed)) or not fixed[0] < fixed[1]:
            raise ValueError(f"range: a fixed range needs finite low < high, got {fixed}")
        low, high = float(fixed[0]), float(fixed[1])
        center = min(max(center, low), high)
    else:
        raise ValueError(f"range mode must be one of {', '.join(RANGE_MODES)}, got {mode!r}")
    return ColorLegend(kind, low, center, high)


def _cool_warm_linear(t: np.ndarray) -> np.ndarray:
    """The exact map: linear RGB (N, 3) at t in [0, 1], interpolated in sRGB between the control colours."""
    x = t * (len(_COOL_WARM_SRGB) - 1)
    i = np.minimum(x.astype(int), len(_COOL_WARM_SRGB) - 2)
    f = (x - i)[:, None]
    return srgb_to_linear((1 - f) * _COOL_WARM_SRGB[i] + f * _COOL_WARM_SRGB[i + 1])


_TABLE_INTERVALS = 1024  # a multiple of 8: every control colour is a node, so no kink lies inside an interval
_TABLE = np.ones((_TABLE_INTERVALS + 1, 4), dtype=np.float32)  # linear RGBA at t = k / 1024, and the
_TABLE[:, :3] = _cool_warm_linear(np.linspace(0.0, 1.0, _TABLE_INTERVALS + 1))  # step to the next node
_TABLE_STEP = np.diff(_TABLE, axis=0)


def diverging_rgba(values: np.ndarray, low: float, center: float, high: float) -> np.ndarray:
    """Linear RGBA float32 (N, 4) for ``values``: low -> blue, center -> neutral, high -> red."""
    v = np.asarray(values, dtype=float).ravel()
    scale = max(abs(low), abs(high), abs(center), 1e-300)
    if high - low > _RELATIVE_FLAT * scale:
        below, above = center - low, high - center
        d = v - center
        # half the map per half of the range: t = 0.5 + d / (2 above) above the centre, d / (2 below) below
        with np.errstate(invalid="ignore"):  # inf * 0 in an empty half: set below
            t = np.maximum(d, 0.0)
            t *= 0.5 / above if above > 0 else 0.0
            lower = np.minimum(d, 0.0)
            lower *= 0.5 / below if below > 0 else 0.0
        t += lower
        t += 0.5
        if not above > 0:  # an empty half (a fixed range with the mean clamped to its end) saturates
            t[d > 0] = 1.0
        if not below > 0:
            t[d < 0] = 0.0
        np.copyto(t, 0.5, where=np.isnan(t))  # NaN curvature (a degenerate point): neutral
        np.clip(t, 0.0, 1.0, out=t)
    else:
        t = np.full(v.shape, 0.5)
    x = t * _TABLE_INTERVALS
    i = np.minimum(x.astype(np.intp), _TABLE_INTERVALS - 1)
    step = np.take(_TABLE_STEP, i, axis=0)
    step *= (x - i).astype(np.float32)[:, None]
    rgba = np.take(_TABLE, i, axis=0)
    rgba += step
    return rgba


def curvature_colors(values: np.ndarray, kind: str = "mean", mode: str = "auto",
                     fixed: tuple[float, float] | None = None) -> tuple[np.ndarray, ColorLegend]:
    """Colours (N, 4) and the legend for one curvature field."""
    legend = legend_for(values, kind, mode, fixed)
    return diverging_rgba(values, legend.low, legend.center, legend.high), legend


def principal_curvatures(mean: np.ndarray, gaussian: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """k1 >= k2 from H and K: the roots of k^2 - 2 H k + K = 0 (H^2 - K < 0 from rounding counts as 0)."""
    H = np.asarray(mean, dtype=float)
    disc = np.sqrt(np.maximum(H * H - np.asarray(gaussian, dtype=float), 0.0))
    return H + disc, H - disc
