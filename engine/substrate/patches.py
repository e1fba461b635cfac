"""The shapes of a wettability map: patches that paint their angles over the substrate.

Every patch answers ``contains(x, y)`` (vectorised, closed on its sharp edges) and, when its
boundary is sharp, ``edges(box)``: the pieces of its boundary that meet the axis-aligned box
[x0, x1, y0, y1], as line segments (k, 4) rows (x0, y0, x1, y1) and circles (k, 3) rows
(cx, cy, r). The exact wetting integral (``clipping``) needs nothing else. Periodic patterns
(stripes, checkerboard, pillars) are infinite; they only list the edges inside the box.

Angles are in degrees through the liquid; ``Angles`` holds a region's Young, advancing and
receding angles (receding <= Young <= advancing).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

_NO_SEGMENTS = np.zeros((0, 4))
_NO_CIRCLES = np.zeros((0, 3))


@dataclass(frozen=True)
class Angles:
    """Young, advancing and receding angles of one region (degrees)."""
    young: float
    advancing: float
    receding: float

    def to_dict(self) -> dict:
        out = {"young_angle": self.young}
        if self.advancing != self.young or self.receding != self.young:
            out.update(advancing_angle=self.advancing, receding_angle=self.receding)
        return out

    def get(self, kind: str) -> float:
        return getattr(self, kind)


@dataclass(frozen=True)
class Patch:
    """Base of all patches: its angles; subclasses add the geometry. A ``sharp`` patch has one angle
    of each kind all over it (the exact wetting integral and ``Wettability.angle`` rely on it); a
    patch whose angle varies (``Raster``) overrides ``angle_field`` and is not sharp."""
    angles: Angles
    sharp = True

    def contains(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def edges(self, box) -> tuple[np.ndarray, np.ndarray]:
        return _NO_SEGMENTS, _NO_CIRCLES

    def angle_field(self, kind: str, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """The patch's angle of ``kind`` ('young', 'advancing', 'receding') at points it contains."""
        return np.full(np.shape(x), self.angles.get(kind))

    def _dict(self, **geometry) -> dict:
        return {"shape": self.shape, **geometry, **self.angles.to_dict()}


@dataclass(frozen=True)
class Disk(Patch):
    center: tuple = (0.0, 0.0)
    radius: float = 1.0
    shape = "disk"

    def contains(self, x, y):
        return (x - self.center[0]) ** 2 + (y - self.center[1]) ** 2 <= self.radius ** 2

    def edges(self, box):
        return _NO_SEGMENTS, np.array([[self.center[0], self.center[1], self.radius]])

    def to_dict(self):
        return self._dict(center=list(self.center), radius=self.radius)


@dataclass(frozen=True)
class Ring(Patch):
    center: tuple = (0.0, 0.0)
    inner_radius: float = 1.0
    outer_radius: float = 1.5
    shape = "ring"

    def contains(self, x, y):
        r2 = (x - self.center[0]) ** 2 + (y - self.center[1]) ** 2
        return (r2 >= self.inner_radius ** 2) & (r2 <= self.outer_radius ** 2)

    def edges(self, box):
        cx, cy = self.center
        return _NO_SEGMENTS, np.array([[cx, cy, self.inner_radius], [cx, cy, self.outer_radius]])

    def to_dict(self):
        return self._dict(center=list(self.center), inner_radius=self.inner_radius, outer_radius=self.outer_radius)


@dataclass(frozen=True)
class Polygon(Patch):
    vertices: tuple = ()
    shape = "polygon"

    def contains(self, x, y):
        """Even-odd rule, vectorised over points (a loop over the few edges only); points on an
        edge count as inside up to rounding."""
        x, y = np.asarray(x, float), np.asarray(y, float)
        V = np.asarray(self.vertices)
        inside = np.zeros(np.broadcast(x, y).shape, dtype=bool)
        for (xa, ya), (xb, yb) in zip(V, np.roll(V, -1, axis=0)):
            crosses = (ya > y) != (yb > y)
            with np.errstate(divide="ignore", invalid="ignore"):
                xc = xa + (y - ya) * (xb - xa) / (yb - ya)
            inside ^= crosses & (x < xc)
        return inside

    def edges(self, box):
        V = np.asarray(self.vertices)
        return np.hstack([V, np.roll(V, -1, axis=0)]), _NO_CIRCLES

    def to_dict(self):
        return self._dict(vertices=[list(v) for v in self.vertices])


def _lines_in_box(box, normal: np.ndarray, levels: np.ndarray) -> np.ndarray:
    """Segments of the lines normal . (x, y) = level that cross the box (slightly enlarged)."""
    x0, x1, y0, y1 = box
    pad = 1e-6 * (1.0 + max(x1 - x0, y1 - y0))
    corners = np.array([[x0 - pad, y0 - pad], [x1 + pad, y0 - pad], [x1 + pad, y1 + pad], [x0 - pad, y1 + pad]])
    tangent = np.array([-normal[1], normal[0]])
    along = corners @ tangent
    lo, hi = along.min(), along.max()
    base = levels[:, None] * normal[None, :]
    return np.hstack([base + lo * tangent, base + hi * tangent])


def _levels(lo: float, hi: float, period: float, phase: float) -> np.ndarray:
    """All values phase + k period in [lo, hi]."""
    k0, k1 = np.ceil((lo - phase) / period), np.floor((hi - phase) / period)
    return phase + period * np.arange(k0, k1 + 1)


@dataclass(frozen=True)
class Stripes(Patch):
    """Parallel stripes of ``width`` repeating every ``period``, running along the direction at
    ``angle_deg`` from the x axis; one stripe's centre line passes at signed distance ``offset``
    from the origin (along the stripes' normal (-sin a, cos a))."""
    width: float = 0.4
    period: float = 1.0
    angle_deg: float = 0.0
    offset: float = 0.0
    shape = "stripes"

    @cached_property
    def normal(self) -> np.ndarray:
        a = np.radians(self.angle_deg)
        return np.array([-np.sin(a), np.cos(a)])

    def contains(self, x, y):
        n = self.normal
        s = n[0] * x + n[1] * y - self.offset
        d = np.abs(s - self.period * np.round(s / self.period))
        return d <= 0.5 * self.width

    def edges(self, box):
        n = self.normal
        x0, x1, y0, y1 = box
        proj = np.array([x0, x1]) * n[0], np.array([y0, y1]) * n[1]
        lo, hi = proj[0].min() + proj[1].min(), proj[0].max() + proj[1].max()
        levels = np.concatenate([_levels(lo, hi, self.period, self.offset - 0.5 * self.width),
                                 _levels(lo, hi, self.period, self.offset + 0.5 * self.width)])
        return _lines_in_box(box, n, levels), _NO_CIRCLES

    def to_dict(self):
        return self._dict(width=self.width, period=self.period, angle_deg=self.angle_deg, offset=self.offset)


@dataclass(frozen=True)
class Checkerboard(Patch):
    """Squares of side period / 2 in a checkerboard of ``period``: the square [0, period/2]^2 and
    every other one (i + j even for the square [i, i + 1] x [j, j + 1] in units of period / 2)."""
    period: float = 0.5
    shape = "checkerboard"

    def contains(self, x, y):
        s = 0.5 * self.period
        return (np.floor(x / s) + np.floor(y / s)) % 2 == 0

    def edges(self, box):
        x0, x1, y0, y1 = box
        s = 0.5 * self.period
        vertical = _lines_in_box(box, np.array([1.0, 0.0]), _levels(x0, x1, s, 0.0))
        horizontal = _lines_in_box(box, np.array([0.0, 1.0]), _levels(y0, y1, s, 0.0))
        return np.vstack([vertical, horizontal]), _NO_CIRCLES

    def to_dict(self):
        return self._dict(period=self.period)


@dataclass(frozen=True)
class Pillars(Patch):
    """Square post tops of ``side`` centred on the square lattice of ``pitch`` through the origin."""
    side: float = 0.1
    pitch: float = 0.2
    shape = "pillars"

    def contains(self, x, y):
        p, h = self.pitch, 0.5 * self.side
        dx = np.abs(x - p * np.round(x / p))
        dy = np.abs(y - p * np.round(y / p))
        return (dx <= h) & (dy <= h)

    def edges(self, box):
        x0, x1, y0, y1 = box
        p, h = self.pitch, 0.5 * self.side
        cx = _levels(x0 - h, x1 + h, p, 0.0)
        cy = _levels(y0 - h, y1 + h, p, 0.0)
        X, Y = (a.ravel() for a in np.meshgrid(cx, cy, indexing="ij"))
        a, b, c, d = (np.stack([X + sx * h, Y + sy * h], axis=1) for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1)))
        return np.vstack([np.hstack([a, b]), np.hstack([b, c]), np.hstack([c, d]), np.hstack([d, a])]), _NO_CIRCLES

    def to_dict(self):
        return self._dict(side=self.side, pitch=self.pitch)


@dataclass(frozen=True)
class Raster(Patch):
    """A grey-level image over ``extent`` [x0, x1, y0, y1]: grey 0 -> min_angle, 1 -> max_angle,
    linearly, bilinearly interpolated between pixel centres (a smooth map inside the extent).
    ``grey`` (rows, columns) in [0, 1]; ``file`` is kept for ``to_dict``. Hysteresis: the
    advancing and receding angles are the interpolated angle plus the offsets of ``angles``
    (advancing - young, receding - young)."""
    file: str = ""
    extent: tuple = (0.0, 1.0, 0.0, 1.0)
    min_angle: float = 0.0
    max_angle: float = 180.0
    grey: np.ndarray | None = None
    shape = "raster"
    sharp = False

    def contains(self, x, y):
        x0, x1, y0, y1 = self.extent
        return (x >= x0) & (x <= x1) & (y >= y0) & (y <= y1)

    def angle_field(self, kind, x, y):
        from .raster import bilinear
        young = self.min_angle + (self.max_angle - self.min_angle) * bilinear(self.grey, self.extent, x, y)
        shift = {"young": 0.0, "advancing": self.angles.advancing - self.angles.young,
                 "receding": self.angles.receding - self.angles.young}[kind]
        return np.clip(young + shift, 0.0, 180.0)

    def to_dict(self):
        out = {"shape": "raster", "file": self.file, "extent": list(self.extent),
               "min_angle": self.min_angle, "max_angle": self.max_angle}
        if self.angles.advancing != self.angles.young or self.angles.receding != self.angles.young:
            out.update(advancing_offset=self.angles.advancing - self.angles.young,
                       receding_offset=self.angles.receding - self.angles.young)
        return out

    def __eq__(self, other):
        return isinstance(other, Raster) and self.to_dict() == other.to_dict()

    def __hash__(self):
        return hash((self.file, self.extent))


SHAPES = {cls.shape: cls for cls in (Disk, Ring, Polygon, Stripes, Checkerboard, Pillars, Raster)}
