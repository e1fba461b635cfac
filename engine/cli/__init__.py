"""Command line of the engine: ``python -m engine <command> ...``.

Commands live in their own modules, each exposing ``add_parser(subparsers)`` that registers its
arguments and sets ``func`` (taking the parsed namespace, returning an exit code).
``run_command`` runs one command in this process and hands back what the command line would have
printed (the sweep runs its cases with it, so a case is exactly a run of the command).
"""
from __future__ import annotations

import argparse
import functools
import io
import json
import sys
from contextlib import redirect_stderr, redirect_stdout
from dataclasses import dataclass

from ..blas_threads import single_blas_thread
from . import fit, loft_table, protocol, relax, sweep

COMMANDS = (relax, loft_table, protocol, fit, sweep)
# The name the engine runs under: "engine" in the repository, "nurbs_droplet" when installed by pip.
PROG = f"python -m {__name__.rpartition('.')[0]}"


class _Parser(argparse.ArgumentParser):
    """argparse that prints one clear line (not the whole usage) for invalid arguments."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog=PROG, description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for command in COMMANDS:
        command.add_parser(sub)
    return parser


def command_parsers() -> dict[str, argparse.ArgumentParser]:
    """Each command's own parser, by command name (``{"relax": ..., "loft-table": ...}``)."""
    for action in build_parser()._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def main(argv: list[str] | None = None) -> int:
    """Run one command; its exit status. Every command runs with one BLAS thread (the engine's small
    dense kernels are faster so, and a sweep's single-threaded workers then compute exactly what a
    serial run of the same command prints)."""
    args = build_parser().parse_args(argv)
    try:
        with single_blas_thread():
            return int(args.func(args) or 0)
    except ValueError as exc:  # bad input that only the engine can judge: one line, non-zero exit
        print(f"{PROG} {args.command}: error: {exc}", file=sys.stderr)
        return 2


@dataclass(frozen=True)
class CommandResult:
    """What ``python -m engine ARGV --json`` would have ended with.

    ``exit_code`` follows the command-line convention (0 done, 2 bad input, 3 not converged or
    stopped early, 4 non-finite numbers); ``result`` is the JSON object of the last stdout line
    (None if the command printed none); ``error`` is the one-line error of a non-zero exit without
    its ``python -m engine CMD: error:`` prefix (None on exit 0).
    """
    exit_code: int
    result: dict | None
    error: str | None


def run_command(argv: list[str]) -> CommandResult:
    """Run one command of this command line in this process, as ``python -m engine ARGV --json``.

    ``--json`` is added when the command has it and ARGV lacks it. stdout and stderr are captured
    (process-wide: run one command at a time per process). An exception other than the engine's
    ValueError (a bug) is caught too and reported as exit code 1 with its one line, so a caller
    looping over many runs goes on.
    """
    argv = [str(a) for a in argv]
    if argv and argv[0] in _commands_with_json() and "--json" not in argv:
        argv.append("--json")
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as exc:  # argparse's bad-input exit
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
        except Exception as exc:  # noqa: BLE001 - a bug in a command: reported, not raised
            first = str(exc).splitlines()[0] if str(exc) else ""
            print(f"python -m {__name__.rpartition('.')[0]} {argv[0] if argv else ''}: error: "
                  f"{type(exc).__name__}: {first}", file=sys.stderr)
            code = 1
    return CommandResult(code, _last_json(out.getvalue()), None if code == 0 else _last_error(err.getvalue()))


@functools.lru_cache(maxsize=1)
def _commands_with_json() -> frozenset:
    return frozenset(name for name, p in command_parsers().items() if "--json" in p._option_string_actions)


def _last_json(text: str) -> dict | None:
    lines = [line for line in text.splitlines() if line.strip()]
    if not lines:
        return None
    try:
        value = json.loads(lines[-1])
    except json.JSONDecodeError:
        return None
    return value if isinstance(value, dict) else None


def _last_error(text: str) -> str:
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    if not lines:
        return "no error message"
    line = lines[-1]
    marker = ": error: "  # "python -m engine relax: error: ..." under whichever name the engine runs
    return line.split(marker, 1)[1] if line.startswith("python -m ") and marker in line else line
