"""Input checks shared by the NURBS core.

Every public entry point validates its arguments up front so that bad input fails with a
``ValueError`` naming the parameter and the allowed range, instead of a ZeroDivisionError or
an IndexError deep inside an algorithm (a pitfall seen in other NURBS libraries).
"""
from __future__ import annotations

import numbers

import numpy as np


def check_integer(value, name: str, minimum: int = 0, maximum: int | None = None) -> int:
    """Return ``value`` as an int, or raise naming ``name`` and the allowed range (bools are refused)."""
    allowed = f">= {minimum}" if maximum is None else f"from {minimum} to {maximum}"
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} must be an integer {allowed}, got {value!r}")
    if value < minimum or (maximum is not None and value > maximum):
        raise ValueError(f"{name} must be an integer {allowed}, got {value}")
    return int(value)


def check_degree(degree, name: str = "degree", minimum: int = 1) -> int:
    """Return ``degree`` as an int, or raise if it is not an integer >= ``minimum``."""
    return check_integer(degree, name, minimum)


def check_order(order, name: str = "order") -> int:
    """Derivative orders are integers >= 0."""
    return check_degree(order, name, minimum=0)


def finite_array(values, name: str, ndim: int | None = None, last: int | tuple | None = None) -> np.ndarray:
    """Convert to a float64 array and check it is finite and of the expected shape.

    ``ndim`` fixes the number of dimensions; ``last`` the size (or allowed sizes) of the last axis.
    """
    try:
        arr = np.asarray(values, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be an array of real numbers: {exc}") from None
    if ndim is not None and arr.ndim != ndim:
        raise ValueError(f"{name} must be a {ndim}-D array, got shape {arr.shape}")
    if last is not None:
        allowed = (last,) if isinstance(last, int) else tuple(last)
        if arr.ndim == 0 or arr.shape[-1] not in allowed:
            sizes = " or ".join(str(a) for a in allowed)
            raise ValueError(f"{name} must have {sizes} coordinates on its last axis, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite (no NaN or inf)")
    return arr


def check_real(value, name: str) -> float:
    """A finite real number (a Python or numpy scalar, or a 0-d array; not a bool or a string)."""
    if not isinstance(value, (bool, np.bool_, str, bytes)):
        try:
            arr = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            arr = None
        if arr is not None and arr.ndim == 0 and np.isfinite(arr):
            return float(arr)
    raise ValueError(f"{name} must be a finite real number, got {value!r}")


def check_positive(value, name: str) -> float:
    """A finite real number > 0 (radii, lengths, heights)."""
    x = check_real(value, name)
    if not x > 0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    return x


def check_knot_vector(knots, degree: int, name: str = "knots") -> tuple[np.ndarray, int]:
    """A knot vector on its own (the number of control points follows from its length).

    Returns the knots as an array and n = len(knots) - degree - 1. Rules: finite, 1-D, at least
    2 degree + 2 values, non-decreasing and a domain [U[p], U[n]] of positive length.
    """
    U = finite_array(knots, name, ndim=1)
    n = U.size - degree - 1
    if n < degree + 1:
        raise ValueError(
            f"{name}: {U.size} values give {n} control points for degree {degree}; "
            f"at least degree + 1 = {degree + 1} are needed (len({name}) >= 2 * degree + 2)")
    if np.any(np.diff(U) < 0):
        raise ValueError(f"{name} must be non-decreasing")
    if not U[n] > U[degree]:
        raise ValueError(f"{name} must span a domain [U[degree], U[n]] of positive length, got "
                         f"[{U[degree]}, {U[n]}]")
    return U, n


def check_knots(knots, degree: int, n_ctrl: int, name: str = "knots") -> np.ndarray:
    """Validate a knot vector for ``n_ctrl`` control points of the given degree.

    Rules (The NURBS Book, Sec. 2.2): length n_ctrl + degree + 1, non-decreasing, a domain
    [U[p], U[n]] of positive length, and interior multiplicities of at most ``degree`` (so that
    the curve stays continuous).
    """
    U = finite_array(knots, name, ndim=1)
    expected = n_ctrl + degree + 1
    if U.size != expected:
        raise ValueError(
            f"{name} must have len(control points) + degree + 1 = {n_ctrl} + {degree} + 1 = {expected} "
            f"values, got {U.size}")
    if np.any(np.diff(U) < 0):
        raise ValueError(f"{name} must be non-decreasing")
    lo, hi = U[degree], U[n_ctrl]
    if not hi > lo:
        raise ValueError(f"{name} must span a domain [U[degree], U[n]] of positive length, got [{lo}, {hi}]")
    interior = U[degree + 1:n_ctrl]
    if interior.size:
        _, counts = np.unique(interior, return_counts=True)
        if counts.max() > degree:
            raise ValueError(
                f"{name}: an interior knot is repeated {counts.max()} times; at most degree = {degree} is allowed")
    return U


def check_weights(weights, shape: tuple, name: str = "weights") -> np.ndarray | None:
    """Weights are positive finite numbers, one per control point; ``None`` means polynomial."""
    if weights is None:
        return None
    w = finite_array(weights, name)
    if w.shape != tuple(shape):
        raise ValueError(f"{name} must have shape {tuple(shape)} (one per control point), got {w.shape}")
    if np.any(w <= 0):
        raise ValueError(f"{name} must be positive (got minimum {w.min()})")
    return w


def check_parameters(u, lo: float, hi: float, name: str = "u") -> np.ndarray:
    """Parameters must lie in the domain [lo, hi]; values a few ulps outside are clipped."""
    arr = finite_array(u, name)
    tol = 1e-12 * max(1.0, abs(lo), abs(hi))
    if arr.size and (arr.min() < lo - tol or arr.max() > hi + tol):
        raise ValueError(f"{name} must lie in the domain [{lo}, {hi}], got values in [{arr.min()}, {arr.max()}]")
    return np.clip(arr, lo, hi)


def check_choice(value, name: str, choices) -> str:
    if value not in choices:
        allowed = ", ".join(repr(c) for c in choices)
        raise ValueError(f"{name} must be one of {allowed}, got {value!r}")
    return value
