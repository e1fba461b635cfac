"""Exact rational primitives: circles, surfaces of revolution (A8.1), spheres and tori.

They are the exact references of the test-suite (a NURBS sphere has K = 1/R^2 everywhere) and
a starting point for users who want exact conics.
"""
from __future__ import annotations

import numpy as np

from .curve import NurbsCurve
from .surface import NurbsSurface
from .validation import check_positive, check_real, finite_array

_S = np.sqrt(0.5)
_CIRCLE_KNOTS = np.array([0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1], dtype=float)
_CIRCLE_UNIT = np.array([[1, 0], [1, 1], [0, 1], [-1, 1], [-1, 0], [-1, -1], [0, -1], [1, -1], [1, 0]], float)
_CIRCLE_WEIGHTS = np.array([1, _S, 1, _S, 1, _S, 1, _S, 1])


def circle(radius: float = 1.0, center=(0.0, 0.0)) -> NurbsCurve:
    """Full circle as a 9-point rational quadratic, counter-clockwise from (center + (r, 0))."""
    radius = check_positive(radius, "radius")
    c = finite_array(center, "center", ndim=1, last=2)
    return NurbsCurve(c + radius * _CIRCLE_UNIT, _CIRCLE_KNOTS, 2, _CIRCLE_WEIGHTS)


def revolve(profile: NurbsCurve) -> NurbsSurface:
    """Surface of revolution of a profile in the (x, z) half-plane about the z axis (A8.1).

    u follows the profile, v goes once counter-clockwise around z (seen from +z). The control
    net is the tensor product of the profile with the 9-point circle, weights multiplied.
    """
    if not isinstance(profile, NurbsCurve):
        raise ValueError(f"profile must be a NurbsCurve, got {type(profile).__name__}")
    if profile.dimension != 2:
        raise ValueError("profile must be a 2-D curve in the (x, z) half-plane")
    xz = profile.control_points
    if np.any(xz[:, 0] < 0):
        raise ValueError("profile must lie in x >= 0 (the half-plane it is revolved from)")
    w = np.ones(len(xz)) if profile.weights is None else profile.weights
    P = np.empty((len(xz), 9, 3))
    P[..., 0] = xz[:, :1] * _CIRCLE_UNIT[:, 0]
    P[..., 1] = xz[:, :1] * _CIRCLE_UNIT[:, 1]
    P[..., 2] = xz[:, 1:2]
    return NurbsSurface(P, profile.knots, _CIRCLE_KNOTS, profile.degree, 2, np.outer(w, _CIRCLE_WEIGHTS))


def sphere(radius: float = 1.0) -> NurbsSurface:
    """Sphere centred at the origin, u from the north pole (u = 0) to the south pole; normal outward."""
    radius = check_positive(radius, "radius")
    half = radius * np.array([[0, 1], [1, 1], [1, 0], [1, -1], [0, -1]], dtype=float)
    profile = NurbsCurve(half, [0, 0, 0, 0.5, 0.5, 1, 1, 1], 2, [1, _S, 1, _S, 1])
    return revolve(profile)


def torus(major: float, minor: float) -> NurbsSurface:
    """Torus about the z axis with tube radius ``minor`` < ``major``; normal outward."""
    major, minor = check_real(major, "major"), check_real(minor, "minor")
    if not (major > minor > 0):
        raise ValueError(f"torus needs major > minor > 0, got major={major}, minor={minor}")
    # the tube profile runs clockwise in (x, z): top, outer equator, bottom, inner equator
    tube = np.array([[0, 1], [1, 1], [1, 0], [1, -1], [0, -1], [-1, -1], [-1, 0], [-1, 1], [0, 1]], float)
    profile = NurbsCurve(np.array([major, 0.0]) + minor * tube, _CIRCLE_KNOTS, 2, _CIRCLE_WEIGHTS)
    return revolve(profile)
