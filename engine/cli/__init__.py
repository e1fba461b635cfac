"""Command line of the engine: ``python -m engine <command> ...``.

Commands live in their own modules, each exposing ``add_parser(subparsers)`` that registers its
arguments and sets ``func`` (taking the parsed namespace, returning an exit code).
"""
from __future__ import annotations

import argparse
import sys

from . import fit, loft_table, protocol, relax

COMMANDS = (relax, loft_table, protocol, fit)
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


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except ValueError as exc:  # bad input that only the engine can judge: one line, non-zero exit
        print(f"{PROG} {args.command}: error: {exc}", file=sys.stderr)
        return 2
