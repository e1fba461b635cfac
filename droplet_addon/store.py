"""A droplet's state on its Blender object, and the caches that make reading it cheap.

The truth is ``obj.droplet.state``, the engine's JSON (``droplet_to_json``): saved with the file,
restored by undo, private to each object. Decoding it and building a tessellator cost time, so
both are cached per object, tagged with the state's ``token`` - a random string that changes with
every write. Undo, redo or loading a file bring back an older token (or another object), the tag
no longer matches and the cache is rebuilt: a stale cache is never used. The caches are also
dropped outright on undo, redo and file load (see ``handlers``).

Never keep bpy objects across those events: everything here looks objects up on each call.
"""
from __future__ import annotations

import uuid
from dataclasses import dataclass

from . import engine_link, limits, versioning
from .limits import InputError


@dataclass
class _Entry:
    token: str
    droplet: object
    tessellator: object = None
    resolution: int = 0


_cache: dict[tuple[str, str], _Entry] = {}


def clear_cache() -> None:
    _cache.clear()


# ----------------------------------------------------------------- which object is a droplet
def is_droplet(obj) -> bool:
    """Does ``obj`` carry a droplet's surface and state (whether or not the state is intact)?"""
    return obj is not None and obj.type == "MESH" and obj.droplet.role == "SURFACE"


def surface_of(obj):
    """The droplet surface object behind ``obj`` (itself, or the owner of a control grid), else None."""
    if obj is None or obj.type != "MESH":
        return None
    if obj.droplet.role == "SURFACE":
        return obj
    if obj.droplet.role == "CAGE" and is_droplet(obj.droplet.partner):
        return obj.droplet.partner
    return None


def cage_of(obj):
    """The control-grid object of a droplet surface (None if the user deleted it: a deleted object
    may linger in bpy.data while our pointer uses it, but it is in no collection any more)."""
    partner = obj.droplet.partner
    if partner is not None and partner.type == "MESH" and partner.droplet.role == "CAGE" \
            and len(partner.users_collection) > 0:
        return partner
    return None


def active_droplet(context):
    return surface_of(getattr(context, "active_object", None))


def not_a_droplet_message(context) -> str:
    obj = getattr(context, "active_object", None)
    if obj is None:
        return "No active object: create a droplet first (Droplet tab > Create)"
    return f"Active object {obj.name!r} is not a droplet: create one (Droplet tab > Create) or select one"


# ----------------------------------------------------------------- state
def _key(obj) -> tuple[str, str]:
    return obj.droplet.uid, obj.name_full


def load(obj):
    """The Droplet stored on ``obj``; InputError naming the problem if the stored state is damaged."""
    versioning.upgrade(obj)  # a droplet appended from an old file (loaded ones are upgraded on load)
    settings = obj.droplet
    entry = _cache.get(_key(obj))
    if entry is not None and entry.token == settings.token and settings.token:
        return entry.droplet
    eng = engine_link.droplet()
    try:
        drop = eng.droplet_from_json(settings.state)
    except ValueError as exc:
        raise InputError(f"Droplet {obj.name!r}: its stored state is damaged ({exc}); use Reset to go back "
                         "to its start, or create a new droplet") from None
    if not settings.token:
        settings.token = uuid.uuid4().hex
    _cache[_key(obj)] = _Entry(settings.token, drop)
    return drop


def load_start(obj):
    """The unperturbed start (for Reset)."""
    try:
        return engine_link.droplet().droplet_from_json(obj.droplet.start_state)
    except ValueError as exc:
        raise InputError(f"Droplet {obj.name!r}: its stored start state is damaged too ({exc}); "
                         "create a new droplet") from None


def save(obj, drop) -> None:
    """Write ``drop`` as the object's state (new token; the cache keeps the decoded droplet)."""
    settings = obj.droplet
    old = _cache.get(_key(obj))
    settings.state = engine_link.droplet().droplet_to_json(drop)
    settings.token = uuid.uuid4().hex
    entry = _Entry(settings.token, drop)
    if old is not None:  # the tessellator depends on the lofting only: keep it if that is unchanged
        entry.tessellator, entry.resolution = old.tessellator, old.resolution
    _cache[_key(obj)] = entry


def auto_resolution(shape: tuple[int, int]) -> int:
    """Mesh samples per grid interval: about 96 per direction, never fewer than 2."""
    return max(2, round(96 / max(shape)))


def tessellator(obj, drop):
    """A Tessellator for ``drop`` at the object's resolution, reused while the lofting is the same."""
    settings = obj.droplet
    res = settings.resolution or auto_resolution(drop.shape)
    limits.check_range("resolution", res, (1, limits.RESOLUTION[1]))
    key = _key(obj)
    entry = _cache.get(key)
    if entry is None:
        entry = _cache[key] = _Entry(settings.token, drop)
    tess = entry.tessellator
    if tess is None or entry.resolution != res or not tess.fits(drop):
        entry.tessellator = tess = engine_link.droplet().Tessellator(drop, res)
        entry.resolution = res
    return tess
