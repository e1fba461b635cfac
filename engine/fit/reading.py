"""Reading scans: PLY (ASCII, binary little and big endian), XYZ/CSV text, NPY -> (N, 3) points.

PLY is read with numpy alone (the header, then the vertex element's x, y, z; every other property
and element is skipped). The reader is ~80 lines against the plyfile package's ~1000 and a
dependency the add-on would have to bundle: only vertices are needed, and a PLY vertex element is
either whitespace-separated text or fixed-size binary records, which ``np.frombuffer`` reads
directly with a structured dtype. Units are those of the file. Every bad file raises ScanError
with one line saying what is wrong and what to pass.
"""
from __future__ import annotations

import io
import os

import numpy as np

from .errors import ScanError

FORMATS = ("ply", "xyz", "csv", "npy")
MIN_POINTS = 100
_SUFFIXES = {".ply": "ply", ".xyz": "xyz", ".txt": "xyz", ".csv": "csv", ".npy": "npy", ".pts": "xyz"}
_PLY_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2", "int16": "i2",
              "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
              "float": "f4", "float32": "f4", "double": "f8", "float64": "f8"}


def guess_format(path: str) -> str:
    fmt = _SUFFIXES.get(os.path.splitext(str(path))[1].lower())
    if fmt is None:
        raise ScanError(f"{path}: cannot tell the format from the file name; pass format (--format) "
                        f"as one of {', '.join(FORMATS)}")
    return fmt


def read_scan(path, format: str | None = None) -> np.ndarray:
    """The points (N, 3) of a scan file (float64, finite, at least MIN_POINTS of them)."""
    fmt = guess_format(path) if format is None else str(format).lower()
    if fmt not in FORMATS:
        raise ScanError(f"format must be one of {', '.join(FORMATS)}, got {format!r}")
    try:
        with open(path, "rb") as fh:
            raw = fh.read()
    except OSError as exc:
        raise ScanError(f"{path}: cannot read the file ({exc.strerror}); pass an existing scan file") from None
    if not raw.strip():
        raise ScanError(f"{path}: the file is empty; pass a scan with at least {MIN_POINTS} points")
    reader = {"ply": _read_ply, "npy": _read_npy}.get(fmt, _read_text)
    return check_points(reader(raw, path), str(path))


def check_points(points, name: str = "points") -> np.ndarray:
    """The scan as a finite (N, 3) float64 array with N >= MIN_POINTS, else ScanError."""
    try:
        pts = np.asarray(points, dtype=float)
    except (TypeError, ValueError):
        raise ScanError(f"{name}: not numeric points; pass an (N, 3) array of x, y, z") from None
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise ScanError(f"{name}: points must be an (N, 3) array of x, y, z, got shape {pts.shape}")
    bad = ~np.isfinite(pts).all(axis=1)
    if bad.any():
        raise ScanError(f"{name}: {int(bad.sum())} points have NaN or infinite coordinates (first at row "
                        f"{int(np.argmax(bad))}); remove them from the scan")
    if pts.shape[0] < MIN_POINTS:
        raise ScanError(f"{name}: {pts.shape[0]} points, a fit needs at least {MIN_POINTS}; pass a denser scan")
    return pts


def _read_npy(raw: bytes, path) -> np.ndarray:
    try:
        arr = np.load(io.BytesIO(raw), allow_pickle=False)
    except (ValueError, OSError, EOFError) as exc:
        raise ScanError(f"{path}: not a readable .npy array ({exc}); pass an (N, 3) float array saved by np.save") from None
    if arr.dtype.names and all(k in arr.dtype.names for k in "xyz"):
        arr = np.stack([arr[k] for k in "xyz"], axis=-1)
    return arr


def _read_text(raw: bytes, path) -> np.ndarray:
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ScanError(f"{path}: not a text file; pass XYZ/CSV text with x, y, z columns (or --format ply|npy)") from None
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith(("#", "//"))]
    if not lines:
        raise ScanError(f"{path}: no data lines; pass a scan with at least {MIN_POINTS} points")
    delim = "," if "," in lines[-1] else (";" if ";" in lines[-1] else None)
    cols = [0, 1, 2]
    first = [c.strip().strip('"').lower() for c in lines[0].split(delim)]
    try:
        [float(c) for c in first]
    except ValueError:  # a header line
        if all(k in first for k in "xyz"):
            cols = [first.index(k) for k in "xyz"]
        lines = lines[1:]
    try:
        data = np.loadtxt(io.StringIO("\n".join(lines)), delimiter=delim, usecols=cols, ndmin=2)
    except (ValueError, IndexError) as exc:
        raise ScanError(f"{path}: garbled text data ({str(exc).splitlines()[0]}); pass one point per line, "
                        f"x y z separated by spaces, commas or semicolons") from None
    return data


def _read_ply(raw: bytes, path) -> np.ndarray:
    end = raw.find(b"end_header")
    if not raw.startswith(b"ply") or end < 0:
        raise ScanError(f"{path}: not a PLY file (no 'ply' magic or no 'end_header'); pass --format for other files")
    header = raw[:end].decode("ascii", "replace").splitlines()
    body = raw[raw.index(b"\n", end) + 1:] if b"\n" in raw[end:] else b""
    fmt, elements = None, []  # elements: [name, count, [(prop, type) or (prop, None) for lists]]
    for line in header[1:]:
        words = line.split()
        if not words or words[0] in ("comment", "obj_info"):
            continue
        if words[0] == "format" and len(words) >= 2:
            fmt = words[1]
        elif words[0] == "element" and len(words) == 3:
            elements.append([words[1], int(words[2]) if words[2].isdigit() else -1, []])
        elif words[0] == "property" and elements:
            is_list = len(words) >= 5 and words[1] == "list"
            typ = None if is_list else _PLY_TYPES.get(words[1])
            if not is_list and typ is None:
                raise ScanError(f"{path}: PLY property type {words[1]!r} unknown; pass a standard PLY file")
            elements[-1][2].append((words[-1], typ, tuple(words[2:4]) if is_list else None))
    if fmt not in ("ascii", "binary_little_endian", "binary_big_endian"):
        raise ScanError(f"{path}: PLY format {fmt!r} unknown; pass ascii, binary_little_endian or binary_big_endian PLY")
    names = [e[0] for e in elements]
    if "vertex" not in names:
        raise ScanError(f"{path}: PLY has no vertex element; pass a PLY with vertex x, y, z")
    vertex = elements[names.index("vertex")]
    props = [p[0] for p in vertex[2]]
    if vertex[1] < 0 or not all(k in props for k in "xyz"):
        raise ScanError(f"{path}: PLY vertex element lacks x, y or z (or its count); pass vertices with x, y, z")
    before = elements[:names.index("vertex")]
    count = vertex[1]
    if fmt == "ascii":
        lines = body.decode("ascii", "replace").splitlines()
        skip = sum(e[1] for e in before)
        rows = lines[skip:skip + count]
        if len(rows) < count:
            raise ScanError(f"{path}: PLY is truncated: {len(rows)} of {count} vertex lines; pass the whole file")
        try:
            data = np.loadtxt(io.StringIO("\n".join(rows)), usecols=[props.index(k) for k in "xyz"], ndmin=2)
        except (ValueError, IndexError) as exc:
            raise ScanError(f"{path}: garbled PLY vertex lines ({str(exc).splitlines()[0]}); pass a valid PLY") from None
        return data
    if any(p[1] is None for e in before + [vertex] for p in e[2]):
        raise ScanError(f"{path}: binary PLY with list properties before or in the vertex element; "
                        f"pass vertices first (as Blender and most scanners write them)")
    order = "<" if fmt == "binary_little_endian" else ">"
    offset = sum(e[1] * np.dtype([(p[0], order + p[1]) for p in e[2]]).itemsize for e in before)
    dtype = np.dtype([(p[0], order + p[1]) for p in vertex[2]])
    if len(body) < offset + count * dtype.itemsize:
        have = max(0, (len(body) - offset) // dtype.itemsize)
        raise ScanError(f"{path}: PLY is truncated: {have} of {count} vertices; pass the whole file")
    rec = np.frombuffer(body, dtype=dtype, count=count, offset=offset)
    return np.stack([rec[k].astype(float) for k in "xyz"], axis=-1)
