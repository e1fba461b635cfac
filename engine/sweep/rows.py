"""One row of the results per case: its options, its status, and the command's JSON flattened.

Columns: ``case`` (the case's number in the product), the case's options (the spec's keys, fixed
ones first), ``status``, then the command's JSON keys with nested objects flattened by a dot
(``base_radius.mean``). A list (``base_center``, a protocol's ``states``) is kept as JSON text in
one cell. A result key equal to an option's name (relax reports the ``volume`` it reached, the spec
sets the ``volume`` it asked for) gets the prefix ``result.``.

``status`` is ``ok`` (exit 0, converged), ``not converged: <the solver's message>`` (numbers kept),
``error: <the command's one-line error>``, or ``worker died: ...`` when Dask gave up on the case.
"""
from __future__ import annotations

import json

from ..cli import CommandResult

FIRST_COLUMNS = ("case",)
STATUS = "status"


def flatten(result: dict, prefix: str = "") -> dict:
    """``{"a": {"b": 1}, "c": [1, 2]}`` -> ``{"a.b": 1, "c": "[1, 2]"}``: dot-joined keys, lists as JSON."""
    out = {}
    for key, value in result.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, f"{name}."))
        elif isinstance(value, (list, tuple)):
            out[name] = json.dumps(value)
        else:
            out[name] = value
    return out


def status_of(outcome: CommandResult) -> str:
    """The case's status from the command's exit code, JSON and one-line error (see the module doc)."""
    result = outcome.result or {}
    if outcome.exit_code == 0 and result.get("converged", True) is not False:
        return "ok"
    if (outcome.exit_code in (0, 3)) and result.get("converged") is False:
        return f"not converged: {result.get('message') or outcome.error or 'no message'}"
    return f"error: {outcome.error or f'exit code {outcome.exit_code}'}"


def case_row(index: int, options: dict, status: str, result: dict | None) -> dict:
    """The row of a case (option values that are lists are kept as JSON text, as in the results file)."""
    row = {"case": index}
    row.update({k: json.dumps(v) if isinstance(v, list) else v for k, v in options.items()})
    row[STATUS] = status
    for key, value in flatten(result or {}).items():
        row[f"result.{key}" if key in row else key] = value
    return row
