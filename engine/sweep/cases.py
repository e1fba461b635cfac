"""The cases of a sweep: the Cartesian product of ``vary``, each checked and turned into a command line.

Every check that can be made before anything runs is made here, so a bad spec fails at once with
one line naming its key: an unknown command or option (against the command's own parser), a value
the option's parser rejects (each varied value is parsed in a case of its own), options the command
requires but the spec lacks, a path into a document (``substrate.patches[0].radius``) that the
file does not have, and a document value its loader rejects.
"""
from __future__ import annotations

import itertools
import json
import re
from dataclasses import dataclass
from pathlib import Path

from .document import check_path, load_document, split_key, with_value
from .options import CommandOptions, normalise
from .spec import SpecError, SweepSpec


@dataclass(frozen=True)
class Document:
    """A case's own copy of a JSON file an option names: written to a temporary file when the case runs,
    whose path replaces ``argv[index]`` (the token ``--option=ORIGINAL``)."""
    index: int
    flag: str
    original: str  # absolute path of the spec's file
    data: dict


@dataclass(frozen=True)
class Case:
    """One run of the command: its number in the product, its options (spec keys and values, fixed
    ones first) and the command line that runs it (without ``--json``)."""
    index: int
    options: dict
    argv: tuple[str, ...]
    documents: tuple[Document, ...] = ()


@dataclass(frozen=True)
class _Source:
    """A JSON file that document keys reach into: the spec key naming it, its flag, path and data."""
    file_key: str
    flag: str
    original: str
    data: dict


def expand_cases(spec: SweepSpec) -> list[Case]:
    """The checked cases of ``spec``, in the order of ``itertools.product`` over ``vary`` (SpecError if bad)."""
    try:
        options = CommandOptions(spec.command)
    except ValueError as exc:
        raise SpecError(f"command: {exc}") from None
    where = {**{k: f"fixed.{k}" for k in spec.fixed}, **{k: f"vary.{k}" for k in spec.vary}}
    for key in spec.option_names:
        try:
            options.action(key if split_key(key) is None else split_key(key)[0])
        except ValueError as exc:
            raise SpecError(f"{where[key]}: {exc}") from None
    sources, paths = _sources(spec, options, where)
    fixed = {k: sources[k].original if k in sources else _absolute(spec.base_dir, v)
             for k, v in spec.fixed.items()}
    vary = {k: [_absolute(spec.base_dir, v) for v in values] for k, values in spec.vary.items()}
    first = {**fixed, **{k: values[0] for k, values in vary.items()}}
    _check_parse(options, spec, first, where)
    for key, values in vary.items():
        for i, value in enumerate(values[1:], start=1):
            message = options.parse_error(_argv(options, {**first, key: value}))
            if message is not None:
                raise SpecError(f"vary.{key}[{i}] = {json.dumps(spec.vary[key][i])}: {message}")
    _check_documents(spec, options, sources, paths, first)

    cases = []
    for index, picks in enumerate(itertools.product(*(range(len(v)) for v in vary.values()))):
        chosen = {**fixed, **{k: vary[k][i] for k, i in zip(vary, picks)}}
        argv = _argv(options, chosen)
        message = options.parse_error(argv)  # each value passed alone; together they may still clash
        if message is not None:
            varied = ", ".join(f"{k} = {json.dumps(spec.vary[k][i])}" for k, i in zip(vary, picks))
            raise SpecError(f"vary: the case {varied}: {message}")
        documents = tuple(Document(argv.index(f"{s.flag}={s.original}"), s.flag, s.original,
                                   _apply(s, paths, chosen)) for s in sources.values())
        spelled = {**spec.fixed, **{k: spec.vary[k][i] for k, i in zip(vary, picks)}}  # as the spec writes them
        cases.append(Case(index, spelled, tuple(argv), documents))
    return cases


def _argv(options: CommandOptions, chosen: dict) -> list[str]:
    """The command line of a case's plain options (document paths are applied to the file, not passed)."""
    return options.argv({k: v for k, v in chosen.items() if split_key(k) is None})


def _apply(source: _Source, paths: dict, chosen: dict) -> dict:
    """``source``'s data with the case's values of the document keys that reach into it."""
    data = source.data
    for key, (file_key, path) in paths.items():
        if file_key == source.file_key:
            data = with_value(data, path, chosen[key])
    return data


def _absolute(base_dir: Path, value):
    """A value naming an existing file is passed as its absolute path, so workers started in another
    folder (a cluster's) find it; the results keep the spec's spelling."""
    if isinstance(value, str) and ("/" in value or "." in value) and (base_dir / value).is_file():
        return str((base_dir / value).resolve())
    return value


def _check_parse(options: CommandOptions, spec: SweepSpec, first: dict, where: dict) -> None:
    """The first case through the parser: required options and every fixed value."""
    message = options.parse_error(_argv(options, first))
    if message is None:
        return
    named = re.search(r"argument (--[\w-]+)", message)
    key = next((k for k in first if split_key(k) is None and named
                and options.flag(options.action(k)) == named.group(1)), None)
    if key is None:
        raise SpecError(f"{spec.command}: {message} (give it in fixed or vary)")
    label = where[key] if key in spec.fixed else f"vary.{key}[0]"
    raise SpecError(f"{label} = {json.dumps(first[key])}: {message}")


def _sources(spec: SweepSpec, options: CommandOptions, where: dict):
    """The files document keys reach into, by their spec key, and each document key's (file key, path)."""
    sources, paths = {}, {}
    for key in spec.option_names:
        if split_key(key) is None:
            continue
        option, path = split_key(key)
        dest = options.action(option).dest
        file_key = next((k for k in spec.fixed if split_key(k) is None and normalise(k) == dest), None)
        if file_key is None or not isinstance(spec.fixed[file_key], str):
            raise SpecError(f"{where[key]}: to vary a value inside {option}'s file, name the file in fixed "
                            f"(e.g. \"fixed\": {{\"{option}\": \"{option}.json\"}})")
        if file_key not in sources:
            file = (spec.base_dir / spec.fixed[file_key]).resolve()
            try:
                sources[file_key] = _Source(file_key, options.flag(options.action(option)), str(file),
                                            load_document(file))
            except ValueError as exc:
                raise SpecError(f"fixed.{file_key}: {exc}") from None
        try:
            check_path(sources[file_key].data, path)
        except ValueError as exc:
            raise SpecError(f"{where[key]}: {spec.fixed[file_key]} has no such value: {exc}") from None
        paths[key] = (file_key, path)
    return sources, paths


def _check_documents(spec: SweepSpec, options: CommandOptions, sources: dict, paths: dict, first: dict):
    """Each document value of the spec through the document's own loader, where the engine has one."""
    for source in sources.values():
        check = DOCUMENT_CHECKS.get(options.action(source.file_key).dest)
        if check is None:
            continue
        namespace = options.parser.parse_args(_argv(options, first)[1:])
        base = _apply(source, paths, first)
        for key, (file_key, path) in paths.items():
            if file_key != source.file_key:
                continue
            values = spec.vary.get(key, [spec.fixed.get(key)])
            for i, value in enumerate(values):
                try:
                    check(with_value(base, path, value), Path(source.original).parent, namespace)
                except ValueError as exc:
                    label = f"vary.{key}[{i}] = {json.dumps(value)}" if key in spec.vary else f"fixed.{key}"
                    raise SpecError(f"{label}: {exc}") from None


def _check_substrate(data: dict, base_dir: Path, namespace) -> None:
    """A substrate document as ``--substrate`` loads it, the angle flags filling what it leaves out."""
    try:
        from ..substrate import substrate_from_dict
    except ImportError:  # an engine without substrates: the command itself will say so
        return
    defaults = {k: getattr(namespace, k) for k in ("young_angle", "advancing_angle", "receding_angle")
                if getattr(namespace, k, None) is not None}
    substrate_from_dict(data, base_dir=base_dir, defaults=defaults or None)


DOCUMENT_CHECKS = {"substrate": _check_substrate}
