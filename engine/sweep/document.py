"""Paths to one value inside a JSON document: ``patches[0].radius``, ``wettability.young_angle``.

A sweep varies a substrate's own parameters through keys like ``substrate.patches[0].radius``:
the part before the first dot or bracket is the option that names the JSON file (``substrate``),
the rest is a path into that file's object. Each case gets a copy of the document with the value
set (``with_value``); the original file is never changed.
"""
from __future__ import annotations

import copy
import json
import re

_TOKEN = re.compile(r"\.?([A-Za-z_][A-Za-z0-9_\-]*)|\[(\d+)\]")


def split_key(key: str) -> tuple[str, str] | None:
    """``"substrate.patches[0].radius"`` -> ``("substrate", "patches[0].radius")``; None for a plain option."""
    match = re.match(r"([A-Za-z][A-Za-z0-9_\-]*)([.\[].*)$", key)
    if match is None:
        return None
    option, rest = match.groups()
    return option, rest[1:] if rest.startswith(".") else rest


def parse_path(path: str) -> list[str | int]:
    """The steps of a path: ``"patches[0].radius"`` -> ``["patches", 0, "radius"]`` (ValueError if
    malformed)."""
    steps, pos = [], 0
    while pos < len(path):
        match = _TOKEN.match(path, pos)
        dotted = match is not None and match.group(0).startswith(".")
        if match is None or (dotted and pos == 0) or (match.group(1) and pos > 0 and not dotted):
            raise ValueError(f"cannot read the path {path!r} at {path[pos:]!r} "
                             "(use names and [index], e.g. patches[0].radius)")
        name, index = match.groups()
        steps.append(name if name is not None else int(index))
        pos = match.end()
    if not steps:
        raise ValueError("the path is empty")
    return steps


def _describe(steps: list[str | int]) -> str:
    return "".join(f"[{s}]" if isinstance(s, int) else (f".{s}" if i else s) for i, s in enumerate(steps))


def check_path(document, path: str) -> None:
    """Raise ValueError naming the first step of ``path`` that ``document`` does not have."""
    node = document
    steps = parse_path(path)
    for i, step in enumerate(steps):
        where = _describe(steps[:i]) or "the top level"
        if isinstance(step, int):
            if not isinstance(node, list):
                raise ValueError(f"{where} is not a list, so it has no [{step}]")
            if step >= len(node):
                raise ValueError(f"{_describe(steps[:i + 1])} does not exist ({where} has {len(node)} entries)")
        else:
            if not isinstance(node, dict):
                raise ValueError(f"{where} is not an object, so it has no key {step!r}")
            if step not in node:
                keys = ", ".join(map(str, node)) or "none"
                raise ValueError(f"{_describe(steps[:i + 1])} does not exist ({where} has the keys {keys})")
        node = node[step]


def with_value(document, path: str, value):
    """A deep copy of ``document`` with the value at ``path`` replaced (the path must exist)."""
    check_path(document, path)
    out = copy.deepcopy(document)
    *head, last = parse_path(path)
    node = out
    for step in head:
        node = node[step]
    node[last] = value
    return out


def load_document(path) -> dict:
    """The JSON object in the file ``path`` (ValueError with one line if it cannot be read)."""
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except OSError as exc:
        raise ValueError(f"cannot read {str(path)!r}: {exc.strerror}") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ValueError(f"{str(path)!r} is not valid JSON: {exc}") from None
    if not isinstance(data, dict):
        raise ValueError(f"{str(path)!r} does not hold a JSON object")
    return data
