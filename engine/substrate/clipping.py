"""Exact integrals of a piecewise-constant function over a region bounded by a smooth closed curve.

For f constant on regions with straight or circular boundaries, Green's theorem splits the
integral over the base B (bounded by the counter-clockwise contact curve C) into

    integral_B f dA = closed integral_C f(C) x dy  +  sum over boundary pieces e inside B of
                      (f_left(e) - f_right(e)) integral_e x dy,

where each region boundary is cut at its crossings with C and with the other boundaries (where
the values on its sides may change), and ``f_left``/``f_right`` are the values on its two sides
(taken just off its midpoint, so the painting order of overlapping patches is respected and a
boundary painted over contributes nothing). Along C, f is constant between consecutive
crossings, so a Gauss-Legendre rule per sub-interval integrates the polynomial x y' exactly;
integral_e x dy of a segment or a circular arc is a closed form. This module holds the boundary
geometry: the edges in a box, their mutual cuts, and the pieces of the edge sum.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from .patches import Patch


@dataclass
class Edges:
    """Region boundaries near the base: segments (ns, 4) (x0, y0, x1, y1) and circles (nc, 3) (cx, cy, r),
    with the patch each came from (to test crossings between boundaries that may cross)."""
    segments: np.ndarray
    circles: np.ndarray
    segment_owner: np.ndarray
    circle_owner: np.ndarray
    crossing_owners: frozenset  # owners whose own edges cross each other (the checkerboard's lines)

    @property
    def empty(self) -> bool:
        return not len(self.segments) and not len(self.circles)


def collect_edges(patches: tuple[Patch, ...], box) -> Edges:
    """The sharp patches' edges that meet ``box`` [x0, x1, y0, y1]; coincident circles kept once."""
    x0, x1, y0, y1 = box
    segs, circs, so, co, crossing = [np.zeros((0, 4))], [np.zeros((0, 3))], [np.zeros(0, int)], [np.zeros(0, int)], set()
    for k, patch in enumerate(patches):
        s, c = patch.edges(box)
        if len(s):
            keep = ((np.minimum(s[:, 0], s[:, 2]) <= x1) & (np.maximum(s[:, 0], s[:, 2]) >= x0)
                    & (np.minimum(s[:, 1], s[:, 3]) <= y1) & (np.maximum(s[:, 1], s[:, 3]) >= y0))
            s = s[keep]
        if len(c):
            keep = ((c[:, 0] - c[:, 2] <= x1) & (c[:, 0] + c[:, 2] >= x0)
                    & (c[:, 1] - c[:, 2] <= y1) & (c[:, 1] + c[:, 2] >= y0))
            c = c[keep]
        segs.append(s)
        circs.append(c)
        so.append(np.full(len(s), k))
        co.append(np.full(len(c), k))
        if patch.shape == "checkerboard":
            crossing.add(k)
    circles = np.vstack(circs)
    circle_owner = np.concatenate(co)
    if len(circles) > 1:  # a ring's inner circle on a disk's edge: one boundary, counted once
        _, first = np.unique(np.round(circles, 12), axis=0, return_index=True)
        first = np.sort(first)
        circles, circle_owner = circles[first], circle_owner[first]
    segments, segment_owner = _merge_collinear(np.vstack(segs), np.concatenate(so))
    return Edges(segments, circles, segment_owner, circle_owner, frozenset(crossing))


def _merge_collinear(S: np.ndarray, owner: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Segments (k, 4) with overlapping collinear ones split at every endpoint of their line and
    each piece kept once (two adjacent polygons sharing an edge, a polygon edge on a stripe edge:
    the jump across a boundary is read from the values on its two sides, so a piece listed twice
    would count twice). A piece several segments cover gets an owner of its own, so that every
    other boundary still cuts it. Lines are matched to 1e-9 of the segments' extent."""
    if len(S) < 2:
        return S, owner
    d = S[:, 2:] - S[:, :2]
    flip = (d[:, 0] < 0) | ((d[:, 0] == 0) & (d[:, 1] < 0))  # one direction per line
    S = np.where(flip[:, None], S[:, [2, 3, 0, 1]], S)
    d = np.where(flip[:, None], -d, d)
    u = d / np.hypot(d[:, 0], d[:, 1])[:, None]
    scale = 1e-9 * (1.0 + float(np.abs(S).max()))
    offset = u[:, 0] * S[:, 1] - u[:, 1] * S[:, 0]  # signed distance of the line from the origin
    key = np.stack([np.round(u[:, 0] / 1e-9), np.round(u[:, 1] / 1e-9), np.round(offset / scale)], axis=1)
    _, line = np.unique(key, axis=0, return_inverse=True)
    line = line.ravel()
    t0, t1 = np.sum(S[:, :2] * u, axis=1), np.sum(S[:, 2:] * u, axis=1)
    order = np.lexsort((t0, line))
    # sorted by start along each line, two segments overlap somewhere iff two consecutive ones do
    same = line[order[1:]] == line[order[:-1]]
    overlap = same & (t0[order[1:]] < t1[order[:-1]] - scale)
    if not np.any(overlap):
        return S, owner
    lines = np.unique(line[order[1:]][overlap])
    keep = ~np.isin(line, lines)
    out, owners, fresh = [S[keep]], [owner[keep]], int(owner.max()) + 1
    for k in lines:
        idx = np.flatnonzero(line == k)
        t = np.unique(np.concatenate([t0[idx], t1[idx]]))
        mid = 0.5 * (t[:-1] + t[1:])
        cover = (t0[idx, None] < mid) & (mid < t1[idx, None])  # (segments, pieces)
        count = cover.sum(axis=0)
        a = S[idx[0], :2] - t0[idx[0]] * u[idx[0]]  # the line's point at t = 0
        for lo, hi, c, col in zip(t[:-1], t[1:], count, cover.T):
            if c:
                out.append(np.concatenate([a + lo * u[idx[0]], a + hi * u[idx[0]]])[None])
                owners.append(np.array([owner[idx[col][0]] if c == 1 else fresh]))
                fresh += c > 1
    return np.vstack(out), np.concatenate(owners)


def circle_position(edges: Edges, which: np.ndarray, P: np.ndarray) -> np.ndarray:
    """Polar angle in [0, 2 pi) of points P around circle ``which``'s centre."""
    K = edges.circles[which]
    return np.mod(np.arctan2(P[:, 1] - K[:, 1], P[:, 0] - K[:, 0]), 2 * np.pi)


def mutual_splits(edges: Edges) -> tuple[tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """Where the boundaries cross each other (between different patches, and within a patch whose
    own edges cross): ((segment rows, parameters t), (circle rows, angles)), flat arrays."""
    S, K = edges.segments, edges.circles
    seg_rows, seg_t, circ_rows, circ_phi = [], [], [], []
    so, co, cross = edges.segment_owner, edges.circle_owner, edges.crossing_owners
    if len(S) > 1:
        i, j = np.triu_indices(len(S), 1)
        mask = (so[i] != so[j]) | np.isin(so[i], list(cross)) if cross else so[i] != so[j]
        i, j = i[mask], j[mask]
        if len(i):
            a, b = S[i, :2], S[j, :2]
            da, db = S[i, 2:] - a, S[j, 2:] - b
            den = da[:, 0] * db[:, 1] - da[:, 1] * db[:, 0]
            ok = np.abs(den) > 1e-300
            w = b - a
            with np.errstate(divide="ignore", invalid="ignore"):
                t = (w[:, 0] * db[:, 1] - w[:, 1] * db[:, 0]) / den
                s = (w[:, 0] * da[:, 1] - w[:, 1] * da[:, 0]) / den
            hit = ok & (t > 0) & (t < 1) & (s > 0) & (s < 1)
            seg_rows += [i[hit], j[hit]]
            seg_t += [t[hit], s[hit]]
    if len(S) and len(K):
        i, j = np.meshgrid(np.arange(len(S)), np.arange(len(K)), indexing="ij")
        i, j = i.ravel(), j.ravel()
        keep = so[i] != co[j]
        i, j = i[keep], j[keep]
        a, d = S[i, :2], S[i, 2:] - S[i, :2]
        f = a - K[j, :2]
        A, B, Cc = np.sum(d * d, 1), 2 * np.sum(f * d, 1), np.sum(f * f, 1) - K[j, 2] ** 2
        disc = B * B - 4 * A * Cc
        for sign in (-1.0, 1.0):
            with np.errstate(invalid="ignore"):
                t = (-B + sign * np.sqrt(np.maximum(disc, 0))) / (2 * A)
            hit = (disc > 0) & (t > 0) & (t < 1)
            P = a[hit] + t[hit, None] * d[hit]
            seg_rows.append(i[hit])
            seg_t.append(t[hit])
            circ_rows.append(j[hit])
            circ_phi.append(np.mod(np.arctan2(P[:, 1] - K[j[hit], 1], P[:, 0] - K[j[hit], 0]), 2 * np.pi))
    if len(K) > 1:
        i, j = np.triu_indices(len(K), 1)
        keep = co[i] != co[j]
        for a, b in zip(i[keep], j[keep]):
            (x0, y0, r0), (x1, y1, r1) = K[a], K[b]
            dist = np.hypot(x1 - x0, y1 - y0)
            if dist <= abs(r0 - r1) or dist >= r0 + r1 or dist == 0:
                continue
            along = (r0 * r0 - r1 * r1 + dist * dist) / (2 * dist)
            h = np.sqrt(max(r0 * r0 - along * along, 0.0))
            mx, my = x0 + along * (x1 - x0) / dist, y0 + along * (y1 - y0) / dist
            for sgn in (-1, 1):
                px, py = mx + sgn * h * (y1 - y0) / dist, my - sgn * h * (x1 - x0) / dist
                circ_rows += [np.array([a]), np.array([b])]
                circ_phi += [np.array([np.mod(np.arctan2(py - y0, px - x0), 2 * np.pi)]),
                             np.array([np.mod(np.arctan2(py - y1, px - x1), 2 * np.pi)])]
    return _flat(seg_rows, seg_t), _flat(circ_rows, circ_phi)


def _flat(rows: list, values: list) -> tuple[np.ndarray, np.ndarray]:
    """(rows, values) lists of arrays as two flat arrays (int, float)."""
    if not rows:
        return np.zeros(0, int), np.zeros(0)
    return np.concatenate(rows).astype(int), np.concatenate(values).astype(float)


def point_in_closed_curve(Q: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Even-odd test of points Q (k, 2) against a closed polygon (N, 2) (a fine sampling of C).

    The crossing abscissae are computed only for the (point, side) pairs whose side straddles the
    point's height (a handful of the k N pairs), where the side's height difference is nonzero.
    """
    if not len(Q):
        return np.zeros(0, dtype=bool)
    ay = polygon[:, 1]
    by = np.concatenate([ay[1:], ay[:1]])
    y = Q[:, 1, None]
    q, e = np.nonzero((ay[None, :] > y) != (by[None, :] > y))
    a, b = polygon[e], polygon[(e + 1) % len(polygon)]
    xc = a[:, 0] + (Q[q, 1] - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
    return (np.bincount(q[Q[q, 0] < xc], minlength=len(Q)) % 2) == 1


def _sides(rows: np.ndarray, position: np.ndarray, flag: np.ndarray, cyclic: bool) -> np.ndarray:
    """Per event of boundaries cut in order (``rows`` sorted, one run per boundary, ``position`` the
    events' positions along it), whether the boundary lies inside the curve just after it: +1
    inside, -1 outside, 0 unknown. ``flag``: +1 where the boundary enters the curve, -1 where it
    leaves, 0 for a cut that is no crossing of the curve. Before a boundary's first crossing it is
    on the other side of it, or on a closed boundary (``cyclic``) on the side its last one left.
    Two crossings at one position (a tangency: their order is rounding's) cancel. Unknown: a
    boundary the curve does not cross, or whose crossings still do not alternate."""
    flag = flag.copy()
    tie = (rows[1:] == rows[:-1]) & (position[1:] == position[:-1]) & (flag[1:] != 0) & (flag[:-1] != 0)
    flag[1:][tie] = 0.0
    flag[:-1][tie] = 0.0
    count = len(rows)
    at = np.arange(count)
    start = np.searchsorted(rows, rows, side="left")
    stop = np.searchsorted(rows, rows, side="right")
    crossing = flag != 0
    last = np.maximum.accumulate(np.where(crossing, at, -1))  # the latest crossing at or before each event
    before = last >= start
    if cyclic:
        wrap = last[stop - 1]  # the boundary's last crossing
        fallback = np.where(wrap >= start, flag[np.maximum(wrap, 0)], 0.0)
    else:
        first = np.minimum.accumulate(np.where(crossing, at, count)[::-1])[::-1]  # the next crossing
        fallback = np.where(first < stop, -flag[np.minimum(first, count - 1)], 0.0)
    side = np.where(before, flag[np.maximum(last, 0)], fallback)
    k = np.flatnonzero(crossing)
    repeat = k[1:][(rows[k[1:]] == rows[k[:-1]]) & (flag[k[1:]] == flag[k[:-1]])]  # enters twice running
    if len(repeat):
        side[np.isin(rows, rows[repeat])] = 0.0
    return side


def edge_pieces(edges: Edges, seg_cuts: tuple, circ_cuts: tuple, polygon: Callable[[], np.ndarray],
                scale: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The boundary pieces inside the curve, for the edge sum sum (f_left - f_right) * integral x dy:
    each piece's midpoint (k, 2), the offset to its left side (k, 2; 1e-9 of ``scale``, the base's
    size) where f_left is read (f_right at minus it), and its integral of x dy (k,).

    ``seg_cuts``: (rows, t, flag), the parameters where segments are cut; ``circ_cuts``: (rows,
    angles, flag) where circles are cut (flat arrays, any order, repeats allowed). ``flag``: +1
    where the boundary enters the curve, -1 where it leaves it, 0 at a cut by another boundary.
    Inside or outside follows from the crossings (``_sides``); a boundary the curve does not cross
    is tested at its pieces' midpoints against ``polygon()``, a fine sampling of the curve (made
    only then: most evaluations cross every boundary they list).
    """
    eps = 1e-9 * scale
    S, K = edges.segments, edges.circles
    mids, lefts, xdys = [np.zeros((0, 2))], [np.zeros((0, 2))], [np.zeros(0)]
    if len(S):
        n = len(S)
        rows = np.concatenate([np.arange(n), np.arange(n), seg_cuts[0]])
        t = np.concatenate([np.zeros(n), np.ones(n), np.clip(seg_cuts[1], 0.0, 1.0)])
        flag = np.concatenate([np.zeros(2 * n), seg_cuts[2]])
        order = np.lexsort((t, rows))
        rows, t, flag = rows[order], t[order], flag[order]
        side = _sides(rows, t, flag, cyclic=False)[:-1]
        piece = (rows[1:] == rows[:-1]) & (t[1:] > t[:-1])
        rows, lo, hi, side = rows[:-1][piece], t[:-1][piece], t[1:][piece], side[piece]
        a, d = S[rows, :2], S[rows, 2:] - S[rows, :2]
        p0, p1 = a + lo[:, None] * d, a + hi[:, None] * d
        mid = 0.5 * (p0 + p1)
        inside = _inside(side, mid, polygon)
        mid, d, p0, p1 = mid[inside], d[inside], p0[inside], p1[inside]
        left = np.stack([-d[:, 1], d[:, 0]], axis=1)
        left *= (eps / np.hypot(left[:, 0], left[:, 1]))[:, None]
        mids.append(mid)
        lefts.append(left)
        xdys.append(0.5 * (p0[:, 0] + p1[:, 0]) * (p1[:, 1] - p0[:, 1]))
    if len(K):
        uncut = np.setdiff1d(np.arange(len(K)), circ_cuts[0])  # a whole circle: one piece from angle 0
        rows = np.concatenate([circ_cuts[0], uncut])
        phi = np.concatenate([np.mod(circ_cuts[1], 2 * np.pi), np.zeros(len(uncut))])
        flag = np.concatenate([circ_cuts[2], np.zeros(len(uncut))])
        order = np.lexsort((phi, rows))
        rows, lo, flag = rows[order], phi[order], flag[order]
        side = _sides(rows, lo, flag, cyclic=True)
        last = np.append(rows[1:] != rows[:-1], True)  # a circle's last cut closes on its first
        first = np.searchsorted(rows, rows, side="left")
        hi = np.append(lo[1:], 0.0)
        hi[last] = lo[first[last]] + 2 * np.pi
        piece = hi > lo  # repeated cuts once
        rows, lo, hi, side = rows[piece], lo[piece], hi[piece], side[piece]
        cx, cy, r = K[rows, 0], K[rows, 1], K[rows, 2]
        m = 0.5 * (lo + hi)
        mid = np.stack([cx + r * np.cos(m), cy + r * np.sin(m)], axis=1)
        inside = _inside(side, mid, polygon)
        cx, cy, r, lo, hi, m, mid = (a[inside] for a in (cx, cy, r, lo, hi, m, mid))
        mids.append(mid)
        lefts.append(np.stack([-np.cos(m), -np.sin(m)], axis=1) * eps)  # left of a counter-clockwise circle
        xdys.append(cx * r * (np.sin(hi) - np.sin(lo))
                    + r * r * (0.5 * (hi - lo) + 0.25 * (np.sin(2 * hi) - np.sin(2 * lo))))
    return np.concatenate(mids), np.concatenate(lefts), np.concatenate(xdys)


def _inside(side: np.ndarray, mid: np.ndarray, polygon: Callable[[], np.ndarray]) -> np.ndarray:
    """Pieces inside the curve: by their side where known, else by an even-odd test of their midpoints."""
    inside = side > 0
    unknown = side == 0
    if np.any(unknown):
        inside[unknown] = point_in_closed_curve(mid[unknown], polygon())
    return inside


def edge_distance(edges: Edges, Q: np.ndarray) -> np.ndarray:
    """Distance (k,) from points Q (k, 2) to the nearest edge (inf without edges)."""
    best = np.full(len(Q), np.inf)
    S, K = edges.segments, edges.circles
    if len(S):
        a, d = S[:, :2], S[:, 2:] - S[:, :2]
        t = np.clip(((Q[:, None, :] - a[None]) * d[None]).sum(axis=2) / (d * d).sum(axis=1)[None], 0.0, 1.0)
        near = a[None] + t[..., None] * d[None]
        best = np.minimum(best, np.sqrt(((Q[:, None, :] - near) ** 2).sum(axis=2)).min(axis=1))
    if len(K):
        r = np.sqrt(((Q[:, None, :] - K[None, :, :2]) ** 2).sum(axis=2))
        best = np.minimum(best, np.abs(r - K[None, :, 2]).min(axis=1))
    return best
