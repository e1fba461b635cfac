"""A sweep's specification: which command, the options it keeps fixed, the options it varies.

The file is JSON or TOML (read with tomllib)::

    {"command": "relax",
     "fixed": {"contact_line": "free", "grid": 12},
     "vary": {"volume": [0.5, 1, 2], "young_angle": [60, 90, 120]}}

Options are the command's own long options, spelled with underscores or dashes (``young_angle``,
``young-angle``). A key ``OPTION.PATH`` (``substrate.patches[0].radius``) varies one value inside
the JSON file that OPTION names (see ``engine.sweep.document``). Everything is checked here and by
``engine.sweep.cases`` before a case runs: a bad spec is one ``SpecError`` naming its key.
"""
from __future__ import annotations

import json
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

KEYS = ("command", "fixed", "vary")


class SpecError(ValueError):
    """A sweep specification that cannot run; the message names the key (``vary.volume: ...``)."""


@dataclass(frozen=True)
class SweepSpec:
    """A parsed specification. ``fixed`` and ``vary`` keep the spec's order and spelling; every
    value of ``vary`` is a non-empty list. ``base_dir`` is the folder relative paths are read from
    (the one the sweep is started in)."""
    command: str
    fixed: dict
    vary: dict
    base_dir: Path

    @property
    def option_names(self) -> list[str]:
        """The options that name a case, fixed ones first: the first columns of the results."""
        return [*self.fixed, *self.vary]

    @property
    def case_count(self) -> int:
        return math.prod(len(values) for values in self.vary.values())


def load_spec(path: str | Path, base_dir: str | Path | None = None) -> SweepSpec:
    """Read and check a spec file (``.json`` or ``.toml``); raise ``SpecError`` on any problem."""
    path = Path(path)
    if path.suffix.lower() not in (".json", ".toml"):
        raise SpecError(f"the spec file must end in .json or .toml, got {str(path)!r}")
    try:
        text = path.read_bytes()
    except OSError as exc:
        raise SpecError(f"cannot read the spec file {str(path)!r}: {exc.strerror}") from None
    try:
        data = tomllib.loads(text.decode()) if path.suffix.lower() == ".toml" else json.loads(text)
    except (UnicodeDecodeError, json.JSONDecodeError, tomllib.TOMLDecodeError) as exc:
        raise SpecError(f"{path.name} is not valid {path.suffix[1:].upper()}: {exc}") from None
    return parse_spec(data, Path.cwd() if base_dir is None else base_dir)


def parse_spec(data, base_dir: str | Path = ".") -> SweepSpec:
    """Check the shape of a spec's data (a dict as read from JSON/TOML); option names and values are
    checked against the command by ``engine.sweep.cases.expand_cases``."""
    if not isinstance(data, dict):
        raise SpecError(f"the spec must be an object with the keys {', '.join(KEYS)}, "
                        f"got {type(data).__name__}")
    unknown = [k for k in data if k not in KEYS]
    if unknown:
        raise SpecError(f"{unknown[0]}: unknown key (a spec has {', '.join(KEYS)})")
    command = data.get("command")
    if not isinstance(command, str) or not command:
        raise SpecError("command: missing; name the engine command to run (e.g. \"relax\")")
    fixed = data.get("fixed", {})
    if not isinstance(fixed, dict):
        raise SpecError(f"fixed: must be an object of option: value, got {type(fixed).__name__}")
    vary = data.get("vary")
    if not isinstance(vary, dict) or not vary:
        raise SpecError("vary: must name at least one option with a list of values, "
                        "e.g. {\"volume\": [0.5, 1, 2]}")
    for key, values in vary.items():
        if not isinstance(values, list) or not values:
            raise SpecError(f"vary.{key}: must be a non-empty list of values, got {json.dumps(values)}")
        seen = []
        for value in values:
            if value in seen:
                raise SpecError(f"vary.{key}: the value {json.dumps(value)} is listed twice")
            seen.append(value)
        for value in values:
            _check_value(f"vary.{key}", value)
        if key in fixed:
            raise SpecError(f"vary.{key}: also in fixed; an option is either fixed or varied")
    for key, value in fixed.items():
        _check_value(f"fixed.{key}", value)
    return SweepSpec(command, dict(fixed), dict(vary), Path(base_dir))


def _check_value(where: str, value) -> None:
    """A value is a string, a number, true/false, or a flat list of those (an option taking several)."""
    scalars = (str, int, float, bool)
    if isinstance(value, float) and not math.isfinite(value):
        raise SpecError(f"{where}: must be a finite number, got {value}")
    if isinstance(value, list):
        for item in value:
            if not isinstance(item, scalars) or isinstance(item, list):
                raise SpecError(f"{where}: a list value holds strings, numbers or true/false, "
                                f"got {json.dumps(value)}")
            _check_value(where, item)
    elif not isinstance(value, scalars):
        raise SpecError(f"{where}: must be a string, a number, true/false or a list of those, "
                        f"got {json.dumps(value)}")
