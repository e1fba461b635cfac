"""The substrate a droplet sits on: a wettability map and a topography (``topography``).

A wettability map is a background (Young angle, optional advancing and receding angles) and a
list of patches painted in order: a later patch paints over earlier ones where they overlap.
Point queries ``young_angle``, ``advancing_angle`` and ``receding_angle`` (degrees, vectorised
over arrays) return the angle of the topmost region at each point. Angles lie in [1, 180]
degrees; 180 marks an air gap (Cassie's flat meniscus between pillar tops: wetting it costs
the full liquid-vapour area, and no contact line can rest in it).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .patches import Angles, Patch

KINDS = ("young", "advancing", "receding")


@dataclass(frozen=True)
class Wettability:
    """Background angles and the patches painted over them in order."""
    background: Angles
    patches: tuple = ()

    def angle(self, kind: str, x, y) -> np.ndarray:
        """The angle of ``kind`` (one of ``KINDS``) at (x, y): later patches paint over earlier."""
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        if x.shape != y.shape:
            x, y = np.broadcast_arrays(x, y)
        out = np.full(x.shape, self.background.get(kind))
        for patch in self.patches:
            inside = patch.contains(x, y)
            if patch.sharp:  # a constant angle (an empty mask assigns nothing)
                out[inside] = patch.angles.get(kind)
            elif np.any(inside):
                out[inside] = patch.angle_field(kind, x[inside], y[inside])
        return out

    @property
    def sharp(self) -> bool:
        """Whether every patch has a sharp boundary and a constant angle (no raster)."""
        return all(p.sharp for p in self.patches)

    @property
    def uniform(self) -> bool:
        return not self.patches

    @property
    def has_hysteresis(self) -> bool:
        return any(a.advancing != a.young or a.receding != a.young
                   for a in [self.background] + [p.angles for p in self.patches])


@dataclass(frozen=True)
class Substrate:
    """A wettability map and a topography (``topography.Topography``; None: the flat plane z = 0)."""
    wettability: Wettability
    topography: object = None
    base_dir: str | None = field(default=None, compare=False)

    def young_angle(self, x, y) -> np.ndarray:
        return self.wettability.angle("young", x, y)

    def advancing_angle(self, x, y) -> np.ndarray:
        return self.wettability.angle("advancing", x, y)

    def receding_angle(self, x, y) -> np.ndarray:
        return self.wettability.angle("receding", x, y)

    def angle(self, kind: str, x, y) -> np.ndarray:
        return self.wettability.angle(kind, x, y)

    @property
    def has_hysteresis(self) -> bool:
        return self.wettability.has_hysteresis

    @property
    def uniform(self) -> bool:
        return self.wettability.uniform

    @property
    def background(self) -> Angles:
        return self.wettability.background

    def to_dict(self) -> dict:
        """The JSON form read by ``substrate_from_dict`` (raster files as given, relative to ``base_dir``)."""
        out = self.wettability.background.to_dict()
        if self.base_dir is not None:
            out["base_dir"] = self.base_dir
        out["patches"] = [p.to_dict() for p in self.wettability.patches]
        if self.topography is not None:
            out["topography"] = self.topography.to_dict()
        return out

    def with_topography(self, topography) -> "Substrate":
        """The same wettability on another topography (None: the flat plane z = 0)."""
        from dataclasses import replace
        return replace(self, topography=topography)

    def with_angles(self, **kinds) -> "Substrate":
        """The same map with every region's ``young``/``advancing``/``receding`` replaced (uniform use)."""
        from dataclasses import replace
        bg = replace(self.background, **kinds)
        return replace(self, wettability=replace(self.wettability, background=bg))


def uniform_substrate(young_angle: float, advancing_angle: float | None = None,
                      receding_angle: float | None = None) -> Substrate:
    """A uniform substrate (no patches), with hysteresis when advancing/receding are given."""
    from .parse import substrate_from_dict
    d = {"young_angle": young_angle}
    if advancing_angle is not None:
        d["advancing_angle"] = advancing_angle
    if receding_angle is not None:
        d["receding_angle"] = receding_angle
    return substrate_from_dict(d)
