"""A droplet's substrate for the engine: the picked Substrate object's map and the hysteresis angles.

``physics_changes(obj)`` is what ``settings.physics_changes`` adds to a droplet's physics before
every relaxation, step, bake or protocol: ``{"substrate": Substrate}`` built by the engine from
the picked Substrate object's specification (the droplet's Young angle and, with hysteresis on,
its advancing and receding angles fill in what the specification leaves out; the file's own
keys win), a uniform substrate with hysteresis when none is picked, or ``{"substrate": None}``.
The picked object's topography comes with it; ``check_fits`` refuses a run whose drop stands
where that topography is not defined. ``placed_on`` puts a droplet on a Substrate
object's topography (when one is given to it, or with Place on Substrate).
"""
from __future__ import annotations

import math

from .. import engine_link, limits
from ..limits import InputError
from . import map_object, painting

HYSTERESIS_DEG = (1.0, 180.0)


def hysteresis_defaults(obj) -> dict:
    """Degrees: young_angle and, with hysteresis on, advancing_angle and receding_angle (checked)."""
    w = obj.droplet_wetting
    out = {"young_angle": math.degrees(obj.droplet.young_angle)}
    if w.use_hysteresis:
        adv = limits.check_angle("advancing_angle", w.advancing_angle, HYSTERESIS_DEG)
        rec = limits.check_angle("receding_angle", w.receding_angle, HYSTERESIS_DEG)
        if rec > adv:
            raise InputError(f"receding_angle must be at most advancing_angle ({adv:.4g} degrees), got {rec:.4g}")
        out.update(advancing_angle=adv, receding_angle=rec)
    return out


def physics_changes(obj) -> dict:
    """{"substrate": the engine Substrate of droplet ``obj``, or None for the plain Young angle}."""
    w = getattr(obj, "droplet_wetting", None)
    if w is None:
        return {}
    defaults = hysteresis_defaults(obj)
    picked = w.substrate
    if picked is not None and map_object.is_substrate(picked) and len(picked.users_collection) > 0:
        if picked.droplet_substrate.source == "PAINTED":
            painting.ensure_raster(picked)
        return {"substrate": map_object.substrate_of(picked, defaults=defaults)}
    if w.use_hysteresis:
        eng = map_object.substrate_engine()
        return {"substrate": eng.uniform_substrate(defaults["young_angle"], defaults["advancing_angle"],
                                                   defaults["receding_angle"])}
    return {"substrate": None} if _engine_has_substrates() else {}


def topography_of(drop):
    """The topography the droplet's stored physics sits on (None: flat, or no substrate)."""
    return getattr(getattr(drop.physics, "substrate", None), "topography", None)


def check_fits(obj, drop) -> None:
    """InputError if droplet ``drop`` (``obj``'s state with the physics a run gives it) stands where
    its substrate's topography is not defined, checked by the engine's ``check_domain`` on its data
    points (plan x, y). A pick in the Physics panel does not place the drop, so a bead smaller than
    the drop would otherwise reach the solver and fail on non-finite numbers."""
    topography = topography_of(drop)
    if topography is None:
        return
    points = drop.points
    try:
        topography.check_domain(points[..., 0], points[..., 1], "the drop")
    except ValueError as exc:
        sub = obj.droplet_wetting.substrate
        where = repr(sub.name) if sub is not None else "its substrate"
        raise InputError(f"Droplet {obj.name!r} does not fit on {where} where it stands ({exc}); Place on "
                         f"Substrate sets it on there, or pick another substrate") from None


def placed_on(obj, sub, always: bool = False):
    """Droplet ``obj``'s state placed on Substrate object ``sub`` (the engine's place_on_substrate:
    volume kept, centred where it stood), with the droplet's physics and that substrate; None when
    neither the substrate nor the droplet's current one has a topography (a flat drop stays as it
    is) unless ``always``. InputError naming both objects if the engine refuses."""
    from .. import settings, store
    substrate = map_object.substrate_of(sub, defaults=hysteresis_defaults(obj))
    drop = store.load(obj)
    if not always and substrate.topography is None and topography_of(drop) is None:
        return None
    placement = engine_link.load("droplet.placement")
    try:  # on the substrate it stands on: the engine measures its angle there
        drop = drop.with_physics(**settings.physics_from(obj.droplet))
        return placement.place_on_substrate(drop, substrate)
    except ValueError as exc:
        raise InputError(f"placing {obj.name!r} on {sub.name!r}: {exc}") from None


def _engine_has_substrates() -> bool:
    return "substrate" in getattr(engine_link.droplet().Physics, "__dataclass_fields__", {})
