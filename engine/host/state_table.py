"""A protocol's state table (one relax-JSON dict per recorded state) as flat CSV text.

Nested statistics become columns named ``key_sub`` (``contact_angle_deg_mean``, ``base_radius_max``,
``base_center_0``), in the order the first state gives them; floats keep full precision
(``repr``); a ``jump`` column marks the states reached by a jump of the contact line.
"""
from __future__ import annotations

import csv
import io
from typing import Iterable


def flatten(state: dict, prefix: str = "") -> dict:
    """One level of columns: {"a": {"b": 1}} -> {"a_b": 1}; lists by index."""
    out: dict = {}
    for key, value in state.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, name + "_"))
        elif isinstance(value, (list, tuple)):
            out.update(flatten({str(i): v for i, v in enumerate(value)}, name + "_"))
        else:
            out[name] = value
    return out


def jump_volumes(jumps: Iterable) -> list[float]:
    """The volumes of the jumps (each a number or a dict with a "volume")."""
    return [float(j["volume"] if isinstance(j, dict) else j) for j in jumps]


def states_csv(states: list[dict], jumps: Iterable = ()) -> str:
    """CSV text: ``index``, the flattened state keys and ``jump`` (1 where the state's volume is a jump's)."""
    if not states:
        raise ValueError("states: the protocol recorded no state yet")
    rows = [flatten(s) for s in states]
    fields = ["index"] + [k for k in rows[0]] + [k for r in rows[1:] for k in r if k not in rows[0]]
    fields = list(dict.fromkeys(fields)) + ["jump"]
    at = jump_volumes(jumps)
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=fields, restval="", lineterminator="\n")
    writer.writeheader()
    for i, row in enumerate(rows):
        cells = {k: repr(v) if isinstance(v, float) else v for k, v in row.items()}
        volume = row.get("volume")
        cells.update(index=i, jump=int(volume is not None and any(abs(volume - v) <= 1e-12 * max(1.0, abs(v))
                                                                   for v in at)))
        writer.writerow(cells)
    return out.getvalue()
