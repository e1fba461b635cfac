"""Raster wettability maps: an image read without Pillow or matplotlib, and its bilinear field.

Blender ships neither Pillow nor matplotlib, so PNG files are decoded here with zlib and numpy
(8-bit greyscale, grey + alpha, RGB and RGBA, not interlaced; the PNG specification's five
filter types). ``.npy`` files holding a 2-D array of values in [0, 1] are read too. Row 0 of an
image is its top edge: it maps to y1 of the extent [x0, x1, y0, y1].
"""
from __future__ import annotations

import struct
import zlib

import numpy as np

_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_CHANNELS = {0: 1, 4: 2, 2: 3, 6: 4}  # PNG colour type -> channels (grey, grey+alpha, RGB, RGBA)


def read_png_grey(data: bytes) -> np.ndarray:
    """Grey levels in [0, 1] (rows, columns) of an 8-bit PNG; RGB is averaged, alpha ignored."""
    if not data.startswith(_SIGNATURE):
        raise ValueError("not a PNG file")
    pos, idat, header = 8, [], None
    while pos + 8 <= len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
    if header is None:
        raise ValueError("PNG without a header")
    width, height, depth, colour, _, _, interlace = header
    if depth != 8 or colour not in _CHANNELS or interlace:
        raise ValueError("only 8-bit, non-interlaced grey, grey+alpha, RGB or RGBA PNG images are read "
                         f"(this one: bit depth {depth}, colour type {colour}, interlace {interlace})")
    ch = _CHANNELS[colour]
    raw = np.frombuffer(zlib.decompress(b"".join(idat)), dtype=np.uint8)
    stride = width * ch
    raw = raw[:height * (stride + 1)].reshape(height, stride + 1)
    out = np.zeros((height, stride), dtype=np.int64)
    prev = np.zeros(stride, dtype=np.int64)
    for r in range(height):  # PNG filters run row by row (each row depends on the previous one)
        kind, line = raw[r, 0], raw[r, 1:].astype(np.int64)
        if kind == 0:
            cur = line
        elif kind == 2:
            cur = (line + prev) & 255
        elif kind in (1, 3, 4):
            cur = np.zeros(stride, dtype=np.int64)
            for i in range(stride):  # sequential along the row: rare filters, small maps
                left = cur[i - ch] if i >= ch else 0
                if kind == 1:
                    pred = left
                elif kind == 3:
                    pred = (left + prev[i]) // 2
                else:
                    up_left = prev[i - ch] if i >= ch else 0
                    pa, pb, pc = abs(prev[i] - up_left), abs(left - up_left), abs(left + prev[i] - 2 * up_left)
                    pred = left if pa <= pb and pa <= pc else (prev[i] if pb <= pc else up_left)
                cur[i] = (line[i] + pred) & 255
        else:
            raise ValueError(f"PNG row {r} has unknown filter type {kind}")
        out[r], prev = cur, cur
    pixels = out.reshape(height, width, ch).astype(float) / 255.0
    colour_channels = 1 if ch <= 2 else 3
    return pixels[..., :colour_channels].mean(axis=2)


def read_grey(path: str) -> np.ndarray:
    """Values in [0, 1] (rows, columns) from a .png or .npy file."""
    if path.lower().endswith(".npy"):
        arr = np.load(path, allow_pickle=False)
        if arr.ndim != 2 or arr.size < 1 or not np.all(np.isfinite(arr)):
            raise ValueError("a .npy map must hold a finite 2-D array")
        if arr.min() < 0 or arr.max() > 1:
            raise ValueError("a .npy map must hold values in [0, 1]")
        return arr.astype(float)
    with open(path, "rb") as fh:
        return read_png_grey(fh.read())


def write_png_grey(path: str, grey: np.ndarray) -> None:
    """Write values in [0, 1] (rows, columns) as an 8-bit greyscale PNG (for tests and examples)."""
    g = np.clip(np.round(np.asarray(grey, dtype=float) * 255.0), 0, 255).astype(np.uint8)
    rows = b"".join(b"\x00" + row.tobytes() for row in g)

    def chunk(kind: bytes, body: bytes) -> bytes:
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", g.shape[1], g.shape[0], 8, 0, 0, 0, 0)
    with open(path, "wb") as fh:
        fh.write(_SIGNATURE + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))


def bilinear(grey: np.ndarray, extent: tuple, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Bilinear interpolation of pixel values at (x, y) inside ``extent``; pixel centres sit at
    the centres of a rows x columns tiling of the extent, values clamp at the outer half pixels."""
    x0, x1, y0, y1 = extent
    rows, cols = grey.shape
    fx = np.clip((np.asarray(x, float) - x0) / (x1 - x0) * cols - 0.5, 0.0, cols - 1.0)
    fy = np.clip((y1 - np.asarray(y, float)) / (y1 - y0) * rows - 0.5, 0.0, rows - 1.0)
    i0 = np.minimum(np.floor(fy).astype(int), max(rows - 2, 0))
    j0 = np.minimum(np.floor(fx).astype(int), max(cols - 2, 0))
    i1, j1 = np.minimum(i0 + 1, rows - 1), np.minimum(j0 + 1, cols - 1)
    ty, tx = fy - i0, fx - j0
    top = grey[i0, j0] * (1 - tx) + grey[i0, j1] * tx
    bottom = grey[i1, j0] * (1 - tx) + grey[i1, j1] * tx
    return top * (1 - ty) + bottom * ty
