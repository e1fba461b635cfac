"""The engine takes angles in degrees; a radian value passed by mistake is caught here.

Every contact angle in radians is at most pi, and the engine accepts Young angles from 1 degree,
so ``math.radians(60)`` = 1.047 would silently run as a 1.05-degree drop (and hit the step limit
spreading into a film). An angle of at most ``RADIAN_LOOKALIKE_DEG`` (pi) degrees is physically
possible but rare, and is far more often a radian value: :func:`warn_if_radians` issues an
:class:`AngleUnitWarning` saying what it would be in degrees. It warns, never refuses.
"""
from __future__ import annotations

import math
import warnings

RADIAN_LOOKALIKE_DEG = math.pi


class AngleUnitWarning(UserWarning):
    """An angle in degrees small enough to be a radian value passed by mistake."""


def looks_like_radians(angle_deg: float) -> bool:
    """Whether ``angle_deg`` (degrees) is positive and at most pi: plausibly a value in radians."""
    return 0.0 < angle_deg <= RADIAN_LOOKALIKE_DEG


def warn_if_radians(angle_deg: float, name: str, stacklevel: int = 3) -> None:
    """Warn (AngleUnitWarning) if ``angle_deg`` looks like radians; ``name`` is the parameter's."""
    if looks_like_radians(angle_deg):
        warnings.warn(f"{name} = {angle_deg:g} degrees: the engine takes degrees; if this was meant in "
                      f"radians, it is {math.degrees(angle_deg):.4g} degrees (pass math.degrees(value))",
                      AngleUnitWarning, stacklevel=stacklevel)
