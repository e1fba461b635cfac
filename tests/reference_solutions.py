"""Independent references for the droplet tests, computed here rather than taken from the engine.

- spherical caps from their closed forms (droplet-physics notes);
- the free-line cap that minimises E over the cap family at fixed volume (scipy minimise_scalar);
- the axisymmetric Young-Laplace (Bashforth-Adams) profile with gravity, by shooting on the apex
  curvature with scipy's solve_ivp and brentq; pinned on a given base, by brentq on the angle.
"""
from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, minimize_scalar


def cap_height(a: float, V: float) -> float:
    """Positive root of h^3 + 3 a^2 h - 6 V / pi = 0."""
    return brentq(lambda h: h ** 3 + 3 * a * a * h - 6 * V / np.pi, 0.0, 10 * (V + a + 1))


def cap_angle_deg(a: float, h: float) -> float:
    return float(np.degrees(2 * np.arctan2(h, a)))


def cap_of_volume_angle(V: float, theta_deg: float) -> tuple[float, float, float]:
    """(base radius, height, sphere radius) of the cap of volume V and contact angle theta."""
    t = np.radians(theta_deg)
    R = (3 * V / (np.pi * (2 + np.cos(t)) * (1 - np.cos(t)) ** 2)) ** (1 / 3)
    return R * np.sin(t), R * (1 - np.cos(t)), R


def free_cap_minimiser(V: float, young_deg: float) -> dict:
    """Minimise E(theta) = A_lv - cos(theta_Y) A_sl over caps of volume V (no gravity)."""
    cy = np.cos(np.radians(young_deg))

    def energy(theta_deg):
        a, h, R = cap_of_volume_angle(V, theta_deg)
        return 2 * np.pi * R * h - cy * np.pi * a * a

    res = minimize_scalar(energy, bounds=(1.0, 179.0), method="bounded", options={"xatol": 1e-10})
    a, h, _ = cap_of_volume_angle(V, res.x)
    return {"theta": res.x, "a": a, "h": h, "E": res.fun}


def young_laplace_free(V: float, young_deg: float, G: float) -> dict:
    """Sessile drop with gravity G (= 1 / l_c^2) and a free line at angle theta_Y: height and base radius.

    In units of l_c: arc length s from the apex, x radius, z depth below the apex, phi tangent
    angle, b apex radius of curvature: x' = cos phi, z' = sin phi, phi' = 2/b + z - sin(phi)/x,
    V' = pi x^2 sin phi. Integrate to phi = theta; brentq on log b matches the volume.
    """
    lc = 1.0 / np.sqrt(G)
    V_scaled = V / lc ** 3
    theta = np.radians(young_deg)

    def rhs(s, y, b):
        x, z, phi, vol = y
        curv = 2.0 / b + z - (np.sin(phi) / x if x > 1e-12 else 1.0 / b)
        return [np.cos(phi), np.sin(phi), curv, np.pi * x * x * np.sin(phi)]

    def shoot(log_b):
        b = np.exp(log_b)
        s0 = 1e-6 * b
        y0 = [s0, s0 * s0 / (2 * b), s0 / b, 0.0]
        event = lambda s, y, b: y[2] - theta
        event.terminal, event.direction = True, 1
        sol = solve_ivp(rhs, (s0, 500.0), y0, args=(b,), events=event, rtol=1e-12, atol=1e-14)
        x, z, phi, vol = sol.y_events[0][0]
        return x, z, vol

    log_b = brentq(lambda lb: shoot(lb)[2] - V_scaled, np.log(1e-3), np.log(1e5), xtol=1e-14)
    x, z, vol = shoot(log_b)
    b = np.exp(log_b)
    # exact self-check (vertical force balance) from the notes
    assert abs(vol - (np.pi * x * x * (2 / b + z) - 2 * np.pi * x * np.sin(theta))) < 1e-8 * vol
    return {"h": z * lc, "a": x * lc}


def young_laplace_pinned(V: float, a0: float, G: float,
                         bracket_deg: tuple[float, float] = (10.0, 170.0)) -> dict:
    """Sessile drop of volume V with gravity G pinned on a base of radius a0: its contact angle
    (degrees), height and base radius.

    The pinned drop is the free-line drop whose Young angle gives that base: at fixed V the base
    radius of young_laplace_free falls monotonically with the angle, so brentq on the angle finds it.
    """
    theta = brentq(lambda t: young_laplace_free(V, t, G)["a"] - a0, *bracket_deg, xtol=1e-10)
    sol = young_laplace_free(V, theta, G)
    return {"theta": theta, "h": sol["h"], "a": sol["a"]}
