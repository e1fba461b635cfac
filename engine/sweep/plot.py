"""A picture of one result over the first two varied options (matplotlib, imported only here).

Two varied options: a map, the first option along x, the second along y, one cell per case
coloured by the result (numeric options on their own scale, others as labelled categories); cells
of failed cases stay grey, cases that did not converge are crossed. One varied option: a line.
Further varied options are held at their first value; the title names them and the fixed options.
"""
from __future__ import annotations

import math
from pathlib import Path

from .results import canonical, read_rows
from .spec import SweepSpec

# The result a plot shows when --plot-key is not given.
DEFAULT_KEYS = {"relax": "base_radius.mean"}
FORMATS = (".png", ".pdf", ".svg")


def check_plot_path(path: str | Path) -> None:
    """ValueError (one line) for a plot file that cannot be written."""
    path = Path(path)
    if path.suffix.lower() not in FORMATS:
        raise ValueError(f"--plot must end in {', '.join(FORMATS)}, got {str(path)!r}")
    if not path.parent.is_dir():
        raise ValueError(f"--plot: the folder of {str(path)!r} does not exist")


def _number(value) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        return math.nan
    return number if math.isfinite(number) else math.nan


def plot_key(spec: SweepSpec, rows: list[dict], key: str | None) -> str:
    """The column to plot: ``key``, else the command's default, else the first numeric result column."""
    columns = [c for row in rows for c in row]
    skip = {"case", "status", *spec.option_names}
    numeric = list(dict.fromkeys(c for row in rows for c, v in row.items()
                                 if c not in skip and not isinstance(v, bool) and not math.isnan(_number(v))))
    chosen = key or (DEFAULT_KEYS.get(spec.command) if DEFAULT_KEYS.get(spec.command) in numeric else None) \
        or (numeric[0] if numeric else None)
    if chosen is None:
        raise ValueError("--plot: the results hold no numeric column to plot")
    if chosen not in columns:
        raise ValueError(f"--plot-key: the results have no column {chosen!r} "
                         f"(numeric ones: {', '.join(numeric)})")
    return chosen


def plot_results(spec: SweepSpec, results: str | Path, path: str | Path, key: str | None = None) -> str:
    """Draw ``key`` from the results file over the first two varied options into ``path``; returns the path."""
    check_plot_path(path)
    rows = read_rows(results)
    key = plot_key(spec, rows, key)
    names = list(spec.vary)
    held = {n: canonical(spec.vary[n][0]) for n in names[2:]}
    rows = [r for r in rows if all(canonical(r.get(n)) == v for n, v in held.items())]
    axes_values = [spec.vary[n] for n in names[:2]]
    cells = {}
    for row in rows:
        cells[tuple(canonical(row.get(n)) for n in names[:2])] = (
            _number(row.get(key)), str(row.get("status") or "").startswith("not converged"))

    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.4, 4.8), dpi=110, layout="constrained")
    ax = fig.add_subplot()
    title = f"{spec.command}: {key}"
    shown = {**spec.fixed, **{n: spec.vary[n][0] for n in held}}
    if shown:
        title += "\n" + ", ".join(f"{n} = {v}" for n, v in shown.items())
    ax.set_title(title, fontsize=10)
    if len(names) == 1:
        _line(ax, names[0], axes_values[0], cells, key)
    else:
        _map(fig, ax, names[:2], axes_values, cells, key)
    fig.savefig(path)
    return str(path)


def _positions(values: list) -> tuple[list[float], list[str] | None]:
    """Numeric values on their own scale; anything else as categories 0, 1, 2, ... with labels."""
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return [float(v) for v in values], None
    return [float(i) for i in range(len(values))], [str(v) for v in values]


def _edges(centres: list[float]) -> list[float]:
    """Cell edges halfway between sorted centres (a single centre gets a cell of width 1)."""
    c = sorted(centres)
    if len(c) == 1:
        return [c[0] - 0.5, c[0] + 0.5]
    mids = [(a + b) / 2 for a, b in zip(c, c[1:])]
    return [2 * c[0] - mids[0], *mids, 2 * c[-1] - mids[-1]]


def _line(ax, name: str, values: list, cells: dict, key: str) -> None:
    xs, labels = _positions(values)
    order = sorted(range(len(values)), key=lambda i: xs[i])
    ys = [cells.get((canonical(values[i]),), (math.nan, False)) for i in order]
    ax.plot([xs[i] for i in order], [y for y, _ in ys], "o-")
    crossed = [(xs[i], y) for i, (y, nc) in zip(order, ys) if nc]
    if crossed:
        ax.plot(*zip(*crossed), "x", color="red", markersize=10, label="not converged")
        ax.legend()
    if labels:
        ax.set_xticks(xs, labels)
    ax.set_xlabel(name)
    ax.set_ylabel(key)


def _map(fig, ax, names: list[str], values: list[list], cells: dict, key: str) -> None:
    import numpy as np

    (xs, xlabels), (ys, ylabels) = _positions(values[0]), _positions(values[1])
    xorder = sorted(range(len(xs)), key=lambda i: xs[i])
    yorder = sorted(range(len(ys)), key=lambda j: ys[j])
    z = np.full((len(ys), len(xs)), np.nan)
    crossed = []
    for jj, j in enumerate(yorder):
        for ii, i in enumerate(xorder):
            cell = (canonical(values[0][i]), canonical(values[1][j]))
            value, not_converged = cells.get(cell, (math.nan, False))
            z[jj, ii] = value
            if not_converged:
                crossed.append((xs[i], ys[j]))
    mesh = ax.pcolormesh(_edges(xs), _edges(ys), np.ma.masked_invalid(z), cmap="viridis", shading="flat")
    ax.set_facecolor("0.85")  # failed cases: no value, the grey background shows
    fig.colorbar(mesh, ax=ax, label=key)
    if z.size <= 120:
        finite = z[np.isfinite(z)]
        middle = (finite.min() + finite.max()) / 2 if finite.size else 0.0
        for jj, j in enumerate(yorder):
            for ii, i in enumerate(xorder):
                if np.isfinite(z[jj, ii]):
                    ax.text(xs[i], ys[j], f"{z[jj, ii]:.3g}", ha="center", va="center", fontsize=7,
                            color="black" if z[jj, ii] > middle else "white")
    if crossed:
        ax.plot(*zip(*crossed), "x", color="red", markersize=12, label="not converged")
        ax.legend(loc="upper left", fontsize=8)
    if xlabels:
        ax.set_xticks(xs, xlabels)
    if ylabels:
        ax.set_yticks(ys, ylabels)
    ax.set_xlabel(names[0])
    ax.set_ylabel(names[1])
