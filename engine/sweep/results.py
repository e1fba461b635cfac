"""The results file: one row per finished case, on disk as soon as the case finishes.

CSV rows are appended and flushed one by one (an interrupted run loses at most the row being
written, and ``--resume`` drops a half-written last line). A Parquet file cannot grow row by row
and stay readable, so it is rewritten whole after each case, through a temporary file and an
atomic rename: the file on disk is always a complete table. When a row brings a column the file
does not have yet (the first case that succeeds after cases that failed), the CSV is rewritten the
same way with the wider header.

Resuming identifies a case by its options: the values in the option columns, compared after the
spellings a file may give them (``1``, ``1.0`` and ``"1.0"`` are one volume) are made one.
"""
from __future__ import annotations

import csv
import io
import json
import os
from pathlib import Path

from .rows import STATUS

FORMATS = (".csv", ".parquet")
# Rows of cases Dask gave up on: their worker died, not the case; --resume runs them again.
RETRIED_STATUSES = ("worker died",)


def canonical(value) -> str:
    """One spelling per value, whether it comes from the spec, a CSV cell or a Parquet cell."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(float(value))
    if isinstance(value, (list, tuple)):
        return "[" + ",".join(canonical(v) for v in value) + "]"
    text = str(value)
    if text in ("True", "False", "true", "false"):
        return text.lower()
    try:
        return repr(float(text))
    except ValueError:
        pass
    if text.startswith("["):
        try:
            return canonical(json.loads(text))
        except json.JSONDecodeError:
            pass
    return text


def case_key(values: dict, option_columns: list[str]) -> tuple[str, ...]:
    """A case's identity: its options' values, canonically spelled, in column order."""
    return tuple(canonical(values.get(column)) for column in option_columns)


def check_format(path: str | Path) -> str:
    """The results file's format by its suffix, and for Parquet that pyarrow is there (ValueError if not)."""
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise ValueError(f"--out must end in .csv or .parquet, got {str(path)!r}")
    if suffix == ".parquet":
        try:
            import pyarrow  # noqa: F401
        except ImportError:
            raise ValueError("--out .parquet needs pyarrow: pip install pyarrow (or write .csv)") from None
    return suffix


def read_rows(path: str | Path) -> list[dict]:
    """The rows of a results file (CSV cells as strings, empty ones as None; Parquet cells typed).
    A CSV's half-written last line (no newline at its end) is left out."""
    path = Path(path)
    if check_format(path) == ".parquet":
        import pyarrow.parquet as pq
        return pq.read_table(path).to_pylist()
    text = path.read_text(encoding="utf-8")
    if text and not text.endswith("\n"):
        text = text[:text.rfind("\n") + 1]
    return [{k: (v if v != "" else None) for k, v in row.items()}
            for row in csv.DictReader(io.StringIO(text))]


class ResultsWriter:
    """Writes the rows of finished cases to ``path``; with ``resume`` starts from the rows it holds."""

    def __init__(self, path: str | Path, option_columns: list[str], resume: bool = False):
        self.path = Path(path)
        self.format = check_format(self.path)
        self.option_columns = list(option_columns)
        if not self.path.parent.is_dir():
            raise ValueError(f"--out: the folder of {str(path)!r} does not exist")
        if self.path.exists() and not resume:
            raise ValueError(f"--out {str(path)!r} exists: pass --resume to go on with it, or remove it")
        self.rows: list[dict] = []
        if resume and self.path.exists():
            try:
                self.rows = [r for r in read_rows(self.path)
                             if not str(r.get(STATUS) or "").startswith(RETRIED_STATUSES)]
            except Exception as exc:  # noqa: BLE001 - any unreadable file: one line
                raise ValueError(f"--resume: cannot read {str(path)!r}: {exc}") from None
        self.columns: list[str] = ["case", *self.option_columns, STATUS]
        for row in self.rows:
            self._widen(row)
        self._handle = None
        self._rewrite()

    def done(self) -> set[tuple[str, ...]]:
        """The keys (``case_key``) of the cases the file already holds."""
        return {case_key(row, self.option_columns) for row in self.rows}

    def write(self, row: dict) -> None:
        """Add one case's row and put it on disk before returning."""
        self.rows.append(row)
        if self._widen(row) or self.format == ".parquet":
            self._rewrite()
        else:
            csv.DictWriter(self._handle, self.columns, lineterminator="\n").writerow(_cells(row))
            self._handle.flush()

    def close(self) -> None:
        if self._handle is not None:
            self._handle.close()
            self._handle = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _widen(self, row: dict) -> bool:
        new = [k for k in row if k not in self.columns]
        self.columns.extend(new)
        return bool(new)

    def _rewrite(self) -> None:
        """Write every row to a temporary file and rename it over the results (atomic on POSIX)."""
        self.close()
        tmp = self.path.with_name(f".{self.path.name}.tmp")
        if self.format == ".parquet":
            _write_parquet(tmp, self.columns, self.rows)
        else:
            with open(tmp, "w", newline="", encoding="utf-8") as fh:
                writer = csv.DictWriter(fh, self.columns, lineterminator="\n")
                writer.writeheader()
                writer.writerows(_cells(r) for r in self.rows)
        os.replace(tmp, self.path)
        if self.format == ".csv":
            self._handle = open(self.path, "a", newline="", encoding="utf-8")


def _cells(row: dict) -> dict:
    return {k: "" if v is None else v for k, v in row.items()}


def _write_parquet(path: Path, columns: list[str], rows: list[dict]) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq
    arrays = []
    for column in columns:
        values = [row.get(column) for row in rows]
        try:
            arrays.append(pa.array(values))
        except (pa.ArrowInvalid, pa.ArrowTypeError):  # mixed kinds (a number here, text there): text
            arrays.append(pa.array([None if v is None else str(v) for v in values], pa.string()))
    pq.write_table(pa.Table.from_arrays(arrays, names=columns), path)
