"""Line plots rasterised with numpy alone, for hosts without matplotlib (Blender's Python).

``protocol_plot`` draws a quasi-static protocol: the contact angle (top panel) and the base
radius (bottom panel) against the volume, one marker per recorded state, segments coloured by
the direction of the load step (volume growing: red, the advancing branch; shrinking: blue, the
receding branch), the min-max spread of the angle along the contact line as thin lines, and a
dashed vertical line at each detected jump. Axes carry tick values and labels in a 5 x 7 pixel
bitmap font. The picture is an (H, W, 4) float32 RGBA array in [0, 1], row 0 at the top.
"""
from __future__ import annotations

import math

import numpy as np

# 5 x 7 glyphs, seven rows of five pixels per character ('#' = ink); lowercase is drawn as uppercase.
_GLYPHS = {
    "0": ".###. #...# #..## #.#.# ##..# #...# .###.", "1": "..#.. .##.. ..#.. ..#.. ..#.. ..#.. .###.",
    "2": ".###. #...# ....# ...#. ..#.. .#... #####", "3": "##### ...#. ..#.. ...#. ....# #...# .###.",
    "4": "...#. ..##. .#.#. #..#. ##### ...#. ...#.", "5": "##### #.... ####. ....# ....# #...# .###.",
    "6": "..##. .#... #.... ####. #...# #...# .###.", "7": "##### ....# ...#. ..#.. .#... .#... .#...",
    "8": ".###. #...# #...# .###. #...# #...# .###.", "9": ".###. #...# #...# .#### ....# ...#. .##..",
    ".": "..... ..... ..... ..... ..... .##.. .##..", "-": "..... ..... ..... .###. ..... ..... .....",
    "+": "..... ..#.. ..#.. ##### ..#.. ..#.. .....", "(": "...#. ..#.. .#... .#... .#... ..#.. ...#.",
    ")": ".#... ..#.. ...#. ...#. ...#. ..#.. .#...", "/": "....# ....# ...#. ..#.. .#... #.... #....",
    ",": "..... ..... ..... ..... .##.. ..#.. .#...", ":": "..... .##.. .##.. ..... .##.. .##.. .....",
    " ": "..... ..... ..... ..... ..... ..... .....", "=": "..... ..... ##### ..... ##### ..... .....",
    "A": ".###. #...# #...# ##### #...# #...# #...#", "B": "####. #...# #...# ####. #...# #...# ####.",
    "C": ".###. #...# #.... #.... #.... #...# .###.", "D": "###.. #..#. #...# #...# #...# #..#. ###..",
    "E": "##### #.... #.... ####. #.... #.... #####", "F": "##### #.... #.... ####. #.... #.... #....",
    "G": ".###. #...# #.... #.### #...# #...# .####", "H": "#...# #...# #...# ##### #...# #...# #...#",
    "I": ".###. ..#.. ..#.. ..#.. ..#.. ..#.. .###.", "J": "..### ...#. ...#. ...#. ...#. #..#. .##..",
    "K": "#...# #..#. #.#.. ##... #.#.. #..#. #...#", "L": "#.... #.... #.... #.... #.... #.... #####",
    "M": "#...# ##.## #.#.# #.#.# #...# #...# #...#", "N": "#...# #...# ##..# #.#.# #..## #...# #...#",
    "O": ".###. #...# #...# #...# #...# #...# .###.", "P": "####. #...# #...# ####. #.... #.... #....",
    "Q": ".###. #...# #...# #...# #.#.# #..#. .##.#", "R": "####. #...# #...# ####. #.#.. #..#. #...#",
    "S": ".#### #.... #.... .###. ....# ....# ####.", "T": "##### ..#.. ..#.. ..#.. ..#.. ..#.. ..#..",
    "U": "#...# #...# #...# #...# #...# #...# .###.", "V": "#...# #...# #...# #...# #...# .#.#. ..#..",
    "W": "#...# #...# #...# #.#.# #.#.# #.#.# .#.#.", "X": "#...# #...# .#.#. ..#.. .#.#. #...# #...#",
    "Y": "#...# #...# .#.#. ..#.. ..#.. ..#.. ..#..", "Z": "##### ....# ...#. ..#.. .#... #.... #####",
}
_MASKS = {c: np.array([[ch == "#" for ch in row] for row in g.split()], dtype=bool) for c, g in _GLYPHS.items()}
assert all(m.shape == (7, 5) for m in _MASKS.values())

INK = (0.1, 0.1, 0.1, 1.0)
GRID = (0.86, 0.86, 0.86, 1.0)
UP = (0.80, 0.20, 0.15, 1.0)      # volume growing: the advancing branch
DOWN = (0.15, 0.35, 0.80, 1.0)    # volume shrinking: the receding branch
JUMP = (0.45, 0.45, 0.45, 1.0)


def text_size(text: str, scale: int = 2) -> tuple[int, int]:
    """(width, height) in pixels of ``text`` drawn at ``scale``."""
    return len(text) * 6 * scale - scale, 7 * scale


def draw_text(img: np.ndarray, x: int, y: int, text: str, color=INK, scale: int = 2,
              vertical: bool = False) -> None:
    """Write ``text`` with its top-left corner at column x, row y (``vertical``: rotated 90 degrees
    counter-clockwise, reading upwards from row y); characters without a glyph are left blank."""
    for k, ch in enumerate(text.upper()):
        mask = _MASKS.get(ch)
        if mask is None:
            continue
        big = np.kron(mask, np.ones((scale, scale), dtype=bool))
        if vertical:
            big = np.rot90(big)
            r0, c0 = y - (k + 1) * 6 * scale + scale, x
        else:
            r0, c0 = y, x + k * 6 * scale
        _blit(img, r0, c0, big, color)


def _blit(img, r0, c0, mask, color) -> None:
    h, w = mask.shape
    rs, cs = max(r0, 0), max(c0, 0)
    re, ce = min(r0 + h, img.shape[0]), min(c0 + w, img.shape[1])
    if rs >= re or cs >= ce:
        return
    sub = mask[rs - r0:re - r0, cs - c0:ce - c0]
    img[rs:re, cs:ce][sub] = color


def nice_ticks(lo: float, hi: float, count: int = 5) -> np.ndarray:
    """Round tick values (steps of 1, 2 or 5 times a power of ten) covering [lo, hi]."""
    if not hi > lo:
        lo, hi = lo - 0.5 * (abs(lo) or 1.0), hi + 0.5 * (abs(hi) or 1.0)
    raw = (hi - lo) / max(1, count)
    power = 10.0 ** math.floor(math.log10(raw))
    step = next(m * power for m in (1, 2, 5, 10) if m * power >= raw)
    return np.arange(math.floor(lo / step), math.ceil(hi / step) + 1) * step


def tick_label(value: float, step: float) -> str:
    """A tick value with as many decimals as the step needs."""
    decimals = max(0, -int(math.floor(math.log10(step) + 1e-9)))
    return f"{value:.{decimals}f}" if abs(value) < 1e5 else f"{value:.2g}"


def _line(img, x0, y0, x1, y1, color, width: int = 2, dash: int = 0) -> None:
    """A straight segment in pixel coordinates (floats), ``width`` pixels thick; ``dash`` > 0 draws
    dashes of that many pixels."""
    n = int(max(abs(x1 - x0), abs(y1 - y0))) + 1
    t = np.linspace(0.0, 1.0, n)
    if dash:
        t = t[(np.arange(n) // dash) % 2 == 0]
    xs = np.rint(x0 + t * (x1 - x0)).astype(int)
    ys = np.rint(y0 + t * (y1 - y0)).astype(int)
    half = width // 2
    for dy in range(-half, width - half):
        for dx in range(-half, width - half):
            r, c = ys + dy, xs + dx
            ok = (r >= 0) & (r < img.shape[0]) & (c >= 0) & (c < img.shape[1])
            img[r[ok], c[ok]] = color


def _marker(img, x, y, color, size: int = 7) -> None:
    r0, c0 = int(round(y)) - size // 2, int(round(x)) - size // 2
    _blit(img, r0, c0, np.ones((size, size), dtype=bool), color)


class _Panel:
    """One plot panel: the data range mapped to a pixel box, with ticks, labels and a frame."""

    def __init__(self, img, box, xs, ys_all, x_label, y_label, scale):
        self.img, self.scale = img, scale
        self.left, self.top, self.right, self.bottom = box
        self.xt = nice_ticks(float(np.min(xs)), float(np.max(xs)))
        self.yt = nice_ticks(float(np.min(ys_all)), float(np.max(ys_all)))
        self.x0, self.x1 = float(self.xt[0]), float(self.xt[-1])
        self.y0, self.y1 = float(self.yt[0]), float(self.yt[-1])
        self._axes(x_label, y_label)

    def px(self, x, y):
        fx = (np.asarray(x, float) - self.x0) / (self.x1 - self.x0)
        fy = (np.asarray(y, float) - self.y0) / (self.y1 - self.y0)
        return self.left + fx * (self.right - self.left), self.bottom - fy * (self.bottom - self.top)

    def _axes(self, x_label, y_label):
        img, s = self.img, self.scale
        xstep, ystep = self.xt[1] - self.xt[0], self.yt[1] - self.yt[0]
        for v in self.xt:
            c, _ = self.px(v, self.y0)
            _line(img, c, self.top, c, self.bottom, GRID, 1)
            label = tick_label(v, xstep)
            w, _h = text_size(label, s)
            draw_text(img, int(c - w / 2), self.bottom + 4 * s, label, INK, s)
        for v in self.yt:
            _, r = self.px(self.x0, v)
            _line(img, self.left, r, self.right, r, GRID, 1)
            label = tick_label(v, ystep)
            w, h = text_size(label, s)
            draw_text(img, self.left - w - 4 * s, int(r - h / 2), label, INK, s)
        for a, b, c, d in ((self.left, self.top, self.right, self.top), (self.left, self.bottom, self.right,
                                                                          self.bottom),
                           (self.left, self.top, self.left, self.bottom),
                           (self.right, self.top, self.right, self.bottom)):
            _line(img, a, b, c, d, INK, 2)
        w, _h = text_size(x_label, s)
        draw_text(img, int((self.left + self.right - w) / 2), self.bottom + 16 * s, x_label, INK, s)
        w, _h = text_size(y_label, s)
        draw_text(img, self.left - 50 * s, int((self.top + self.bottom + w) / 2), y_label, INK, s, vertical=True)

    def series(self, xs, ys, markers: bool = True, width: int = 3, colors=None):
        """A polyline through (xs, ys), segment k coloured by volume direction (or ``colors[k]``)."""
        px, py = self.px(xs, ys)
        for k in range(len(px) - 1):
            color = colors[k] if colors is not None else (UP if xs[k + 1] >= xs[k] else DOWN)
            _line(self.img, px[k], py[k], px[k + 1], py[k + 1], color, width)
        if markers:
            for k in range(len(px)):
                _marker(self.img, px[k], py[k], INK, 3 * self.scale + 1)

    def vline(self, x, color=JUMP):
        c, _ = self.px(x, self.y0)
        _line(self.img, c, self.top, c, self.bottom, color, 2, dash=6)


def protocol_plot(volumes, angle_mean, radius, angle_min=None, angle_max=None, jumps=(),
                  width: int = 900, height: int = 1000, scale: int = 2) -> np.ndarray:
    """The protocol's picture: contact angle (degrees) and base radius against volume.

    ``volumes``, ``angle_mean``, ``radius`` (and the optional ``angle_min``/``angle_max`` spread)
    are per recorded state, in protocol order; ``jumps`` are volumes at which the line jumped.
    Returns (height, width, 4) float32 RGBA in [0, 1], row 0 at the top.
    """
    v = np.asarray(volumes, dtype=float)
    if v.size == 0 or not all(np.size(a) == v.size for a in (angle_mean, radius)):
        raise ValueError("protocol_plot: volumes, angles and radii need one value per state (at least one)")
    img = np.ones((height, width, 4), dtype=np.float32)
    s = scale
    left, right = 70 * s, width - 20 * s
    half = height // 2
    spread = [a for a in (angle_min, angle_max) if a is not None]
    top = _Panel(img, (left, 28 * s, right, half - 34 * s), v, np.concatenate([np.ravel(angle_mean), *map(
        np.ravel, spread)]), "volume", "contact angle (deg)", s)
    for extra in spread:
        top.series(v, np.ravel(extra), markers=False, width=1)
    top.series(v, np.ravel(angle_mean))
    bottom = _Panel(img, (left, half + 16 * s, right, height - 34 * s), v, np.ravel(radius), "volume",
                    "base radius", s)
    bottom.series(v, np.ravel(radius))
    for x in jumps:
        top.vline(x)
        bottom.vline(x)
    draw_text(img, left, 8 * s, "contact angle and base radius against volume", INK, s)
    draw_text(img, right - text_size("up  down", s)[0], 8 * s, "up", UP, s)
    draw_text(img, right - text_size("down", s)[0], 8 * s, "down", DOWN, s)
    return img
