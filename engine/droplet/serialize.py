"""Droplets and NURBS surfaces to and from plain JSON-able dicts.

The dict holds everything needed to continue a relaxation after a save and reload: the data
points, layout, degree, meridian clustering, the frozen lofting parameters and the physics. A
damaged dict (missing keys, wrong shapes, NaN, out-of-range values) raises ValueError naming
what is wrong, so a host application can report it instead of crashing. ``"substrate"`` holds
``Substrate.to_dict()`` (null for a uniform Young angle): the one substrate format of the command
line, the add-on and saved states.
"""
from __future__ import annotations

import json

import numpy as np

from ..loft import Lofter
from ..nurbs.surface import NurbsSurface
from ..substrate import substrate_from_dict
from .model import Droplet, Physics

FORMAT = "droplet-state"
VERSION = 1


def droplet_to_dict(droplet: Droplet) -> dict:
    ph = droplet.physics
    return {
        "format": FORMAT, "version": VERSION,
        "layout": droplet.layout, "degree": droplet.degree, "clustering": droplet.clustering,
        "points": droplet.points.tolist(),
        "params_u": droplet.lofter.params_u.tolist(), "params_v": droplet.lofter.params_v.tolist(),
        "physics": {"volume": ph.volume, "contact_line": ph.contact_line, "young_angle": ph.young_angle,
                    "gravity": ph.gravity},
        "substrate": None if ph.substrate is None else ph.substrate.to_dict(),
    }


def droplet_from_dict(data: dict) -> Droplet:
    """Rebuild a Droplet; ValueError (naming the field) for anything damaged or out of range."""
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise ValueError(f"state: not a droplet state (expected format {FORMAT!r})")
    if data.get("version") != VERSION:
        raise ValueError(f"state: unsupported version {data.get('version')!r}, this engine reads {VERSION}")
    try:
        ph = data["physics"]
        substrate = data.get("substrate")
        if substrate is not None:
            try:
                substrate = substrate_from_dict(substrate)
            except ValueError as exc:
                raise ValueError(f"state: substrate.{exc}") from None
        physics = Physics(volume=float(ph["volume"]), contact_line=ph["contact_line"],
                          young_angle=float(ph["young_angle"]), gravity=float(ph["gravity"]),
                          substrate=substrate)
        points = np.asarray(data["points"], dtype=float)
        params_u = np.asarray(data["params_u"], dtype=float)
        params_v = np.asarray(data["params_v"], dtype=float)
        layout, degree = data["layout"], int(data["degree"])
        clustering = float(data.get("clustering", 0.5))
    except KeyError as exc:
        raise ValueError(f"state: missing field {exc}") from None
    except (TypeError, ValueError) as exc:
        raise ValueError(f"state: malformed field ({exc})") from None
    if points.ndim != 3 or points.shape[2] != 3:
        raise ValueError(f"state: points must be an (m, n, 3) grid, got shape {points.shape}")
    if params_u.shape != (points.shape[0],) or params_v.shape != (points.shape[1],):
        raise ValueError("state: params_u and params_v must have one value per grid row and column")
    if not (np.all(np.isfinite(points)) and np.all(np.isfinite(params_u)) and np.all(np.isfinite(params_v))):
        raise ValueError("state: points and parameters must be finite")
    lofter = Lofter(params_u, params_v, degree, degree, periodic_v=layout == "polar")
    return Droplet(points, layout, degree, physics, lofter, clustering)


def droplet_to_json(droplet: Droplet) -> str:
    return json.dumps(droplet_to_dict(droplet))


def droplet_from_json(text: str) -> Droplet:
    try:
        data = json.loads(text)
    except (TypeError, json.JSONDecodeError) as exc:
        raise ValueError(f"state: not valid JSON ({exc})") from None
    return droplet_from_dict(data)


def surface_to_dict(surface: NurbsSurface) -> dict:
    """A NURBS surface as plain data: control points (nu, nv, 3), weights, knots, degrees, periodicity.

    Periodic directions are stored in their wrapped form (the last ``degree`` control points
    repeat the first), which any NURBS reader evaluates correctly on the given knots.
    """
    return {
        "format": "nurbs-surface", "degree_u": surface.degree_u, "degree_v": surface.degree_v,
        "knots_u": surface.knots_u.tolist(), "knots_v": surface.knots_v.tolist(),
        "control_points": surface.control_points.tolist(),
        "weights": None if surface.weights is None else surface.weights.tolist(),
        "periodic_u": surface.periodic_u, "periodic_v": surface.periodic_v,
    }


def surface_from_dict(data: dict) -> NurbsSurface:
    try:
        return NurbsSurface(data["control_points"], data["knots_u"], data["knots_v"], data["degree_u"],
                            data["degree_v"], data.get("weights"), periodic_u=bool(data.get("periodic_u")),
                            periodic_v=bool(data.get("periodic_v")))
    except KeyError as exc:
        raise ValueError(f"surface: missing field {exc}") from None
