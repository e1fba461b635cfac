"""A command's own options, read from its argparse parser: spec names to command-line tokens.

Nothing here lists a command's options by hand: ``relax``, ``protocol``, ``fit`` (or any command
added later) are described by the parser ``python -m engine CMD`` itself uses, so a sweep accepts
exactly what the command accepts.
"""
from __future__ import annotations

import argparse
import difflib
import io
from contextlib import redirect_stderr

from ..cli import command_parsers

# Commands a sweep cannot run (a sweep of sweeps is not a thing).
NOT_SWEEPABLE = ("sweep",)
# Options that write one file per run: every case would overwrite the others' file.
PER_RUN_OUTPUTS = ("history", "save_state", "csv", "plot")
_FLAG_ACTIONS = (argparse._StoreTrueAction, argparse._StoreFalseAction, argparse._StoreConstAction,
                 argparse._CountAction)


def normalise(name: str) -> str:
    """``--young-angle``, ``young-angle`` and ``young_angle`` all name the option ``young_angle``."""
    return name.lstrip("-").replace("-", "_")


def _format(value) -> str:
    """A value as the command line spells it; floats by repr, so they round-trip exactly."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


class CommandOptions:
    """The options of one engine command, by their spec names."""

    def __init__(self, command: str):
        parsers = command_parsers()
        names = [name for name in parsers if name not in NOT_SWEEPABLE]
        if command not in names:
            raise ValueError(f"unknown command {command!r} (a sweep runs one of: {', '.join(names)})")
        self.command = command
        self.parser: argparse.ArgumentParser = parsers[command]
        self._actions: dict[str, argparse.Action] = {}
        for action in self.parser._actions:
            if isinstance(action, argparse._HelpAction):
                continue
            self._actions.setdefault(action.dest, action)
            for string in action.option_strings:
                if string.startswith("--"):
                    self._actions.setdefault(normalise(string), action)

    @property
    def names(self) -> list[str]:
        """The spec names of the command's options (long options by their name, positionals by dest)."""
        actions = {id(a): a for a in self._actions.values()}.values()
        return sorted(normalise(self.flag(a)) if a.option_strings else a.dest
                      for a in actions if a.dest != "json")

    def action(self, name: str) -> argparse.Action:
        """The parser's action of option ``name``; ValueError (naming close matches) if it has none."""
        action = self._actions.get(normalise(name))
        if action is None:
            close = difflib.get_close_matches(normalise(name), self.names, n=3)
            hint = f"did you mean {' or '.join(close)}? " if close else ""
            raise ValueError(f"{self.command} has no option --{name.replace('_', '-')} "
                             f"({hint}its options: {', '.join(self.names)})")
        if action.dest == "json":
            raise ValueError("--json is added by the sweep to every case; leave it out")
        if action.dest in PER_RUN_OUTPUTS:
            raise ValueError(f"--{name.replace('_', '-')} writes one file per run, and every case would "
                             f"overwrite it; leave it out of a sweep")
        return action

    @staticmethod
    def flag(action: argparse.Action) -> str:
        longs = [s for s in action.option_strings if s.startswith("--")]
        return (longs or action.option_strings)[0]

    def is_positional(self, name: str) -> bool:
        return not self.action(name).option_strings

    def tokens(self, name: str, value) -> list[str]:
        """The command-line tokens that pass ``value`` to option ``name``.

        Flags take true/false; an option taking several values (``nargs``) or repeatable (``append``)
        takes a list; any other option given a list gets its items joined by commas (``--center 0,0.5``,
        ``--volumes 1,2,3``). Values are passed as ``--option=value``, so negative numbers stay values.
        """
        action = self.action(name)
        items = value if isinstance(value, list) else [value]
        if not action.option_strings:  # positional
            return [_format(v) for v in items]
        flag = self.flag(action)
        if isinstance(action, _FLAG_ACTIONS):
            if not isinstance(value, bool):
                raise ValueError(f"{flag} is a flag: give true or false, got {value!r}")
            wanted = not isinstance(action, argparse._StoreFalseAction)
            return [flag] if value == wanted else []
        if isinstance(action, argparse._AppendAction):
            return [f"{flag}={_format(v)}" for v in items]
        if action.nargs not in (None, argparse.OPTIONAL):
            return [flag, *(_format(v) for v in items)]
        return [f"{flag}={','.join(_format(v) for v in items)}"]

    def argv(self, options: dict) -> list[str]:
        """``[command, *tokens]`` for a case's options, positionals first in the parser's order."""
        positional = [a.dest for a in self.parser._actions if not a.option_strings]
        first = sorted((k for k in options if self.is_positional(k)),
                       key=lambda k: positional.index(self.action(k).dest))
        rest = [k for k in options if k not in first]
        return [self.command, *(t for k in (*first, *rest) for t in self.tokens(k, options[k]))]

    def parse_error(self, argv: list[str]) -> str | None:
        """The one-line error the command's parser gives for ``argv`` (``[command, ...]``), else None."""
        err = io.StringIO()
        with redirect_stderr(err):
            try:
                self.parser.parse_args(argv[1:] + (["--json"] if "--json" in self.parser._option_string_actions
                                                   else []))
            except SystemExit as exc:
                if exc.code not in (0, None):
                    lines = [line for line in err.getvalue().splitlines() if line.strip()]
                    message = lines[-1] if lines else "invalid arguments"
                    return message.split(": error: ", 1)[-1]
        return None
