"""Run one case in this process: the command itself, through ``engine.cli.run_command``.

A case is exactly ``python -m engine ARGV --json``: same parser, same code, same JSON, so a sweep's
numbers equal those of serial runs of the command. A case whose options reach into a JSON file
(``substrate.patches[0].radius``) gets its own copy of the file, written next to the original (so
paths inside it, relative to the file, still resolve) and removed when the case is done.
"""
from __future__ import annotations

import json
import os
import tempfile
from contextlib import ExitStack, contextmanager
from pathlib import Path

from ..cli import run_command
from .cases import Case, Document
from .rows import case_row, status_of


def run_case(case: Case) -> dict:
    """Run ``case`` and return its results row (never raises for a failing case: its status says why)."""
    argv = list(case.argv)
    with ExitStack() as stack:
        for document in case.documents:
            path = stack.enter_context(_document_file(document))
            argv[document.index] = f"{document.flag}={path}"
        outcome = run_command(argv)
    return case_row(case.index, case.options, status_of(outcome), outcome.result)


@contextmanager
def _document_file(document: Document):
    """A temporary file holding ``document.data``, beside the original if that folder is writable."""
    original = Path(document.original)
    try:
        fd, path = tempfile.mkstemp(prefix=f".{original.stem}.case-", suffix=".json", dir=original.parent)
    except OSError:
        fd, path = tempfile.mkstemp(prefix=f"{original.stem}.case-", suffix=".json")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump(document.data, fh)
        yield path
    finally:
        try:
            os.unlink(path)
        except OSError:
            pass
