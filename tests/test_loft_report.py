"""The loft table (engine.loft.report, ``python -m engine loft-table``) against independent checks.

Each measured quantity is recomputed here from its definition on the lofted surface (with
geometry computed independently where possible: the volume by a plain Gauss rule on the tensor
grid, the radius from the points), the report's degree-99 case must be flagged rather than warn
or crash, and the CLI must print the table and reject bad arguments with a one-line error.
"""
import warnings

import numpy as np
import pytest

from engine import grids
from engine.cli import main
from engine.loft import IllConditionedWarning, Lofter
from engine.loft.report import REPORT_CASE, format_table, hemisphere_row, loft_table


def test_row_recomputed_from_definitions():
    row = hemisphere_row(17, 16, 3, samples=(65, 64))
    pts = grids.hemisphere_polar_grid(17, 16)
    lofter = Lofter.from_points(pts, 3, 3, periodic_v=True)
    s = lofter.loft(pts)
    # volume by the divergence theorem, 6-point Gauss on every knot span (the integrand has degree 8)
    def rule(knots):
        edges = np.unique(knots[(knots >= 0) & (knots <= 1)])
        x6, w6 = np.polynomial.legendre.leggauss(6)
        nodes = (0.5 * (edges[1:, None] + edges[:-1, None]) + 0.5 * np.diff(edges)[:, None] * x6).ravel()
        return nodes, (0.5 * np.diff(edges)[:, None] * w6).ravel()
    (xu, wu), (xv, wv) = rule(s.knots_u), rule(s.knots_v)
    d = s.derivatives_grid(xu, xv, 1)
    z, su, sv = d[..., 0, 0, 2], d[..., 1, 0, :], d[..., 0, 1, :]
    volume = wu @ (z * (su[..., 0] * sv[..., 1] - sv[..., 0] * su[..., 1])) @ wv
    assert row.volume_error == pytest.approx(volume / (2 * np.pi / 3) - 1, abs=1e-13)
    u, v = np.linspace(0, 1, 65), np.linspace(0, 1, 64, endpoint=False)
    assert row.radius_error == pytest.approx(np.abs(np.linalg.norm(s.evaluate_grid(u, v), axis=-1) - 1).max(),
                                             rel=1e-12)
    assert row.curvature_error == pytest.approx(np.abs(s.curvature_grid(u, v).mean - 1).max(), rel=1e-12)
    assert row.residual < 1e-14
    assert (row.condition_u, row.condition_v) == (lofter.collocation_u.condition, lofter.collocation_v.condition)
    assert not row.ill_conditioned
    assert (row.rows, row.columns, row.degree) == (17, 16, 3)


def test_issue_setting_meets_the_issue_tolerances():
    """33 x 32 at degree 3: volume 5e-6, |H - 1| 2e-3 (samples include u = 0, 1), apex normal 1e-5."""
    row = hemisphere_row(33, 32, 3)
    assert abs(row.volume_error) < 5e-6
    assert row.curvature_error < 2e-3
    assert row.apex_normal_error < 1e-5
    assert row.radius_error < 1e-5


def test_report_case_is_flagged_not_raised():
    """Degree 99 on 100 x 100: the warning is caught into the flag; nothing escapes, nothing crashes."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        row = hemisphere_row(*REPORT_CASE, samples=(33, 32))
    assert row.ill_conditioned
    assert row.condition_u > 1e10 and row.condition_v > 1e10
    assert row.degree == 99
    text = format_table([row])
    assert "100x100" in text and " 99 " in text and "yes" in text


def test_higher_degree_converges_faster_on_moderate_grids():
    rows = loft_table([(33, 32, 3), (33, 32, 5), (65, 64, 3)], samples=(65, 64))
    assert rows[1].curvature_error < rows[0].curvature_error / 100  # degree 5 vs 3
    assert rows[2].curvature_error < rows[0].curvature_error / 3    # halving h at degree 3 (h^2)
    assert all(not r.ill_conditioned for r in rows)


def test_bad_cases_name_the_parameter():
    with pytest.raises(ValueError, match="degree"):
        hemisphere_row(17, 16, 16)
    with pytest.raises(ValueError, match="rows"):
        hemisphere_row(3, 16, 2)
    with pytest.raises(ValueError, match="samples"):
        hemisphere_row(17, 16, 3, samples=(1, 8))


def table_rows(out: str) -> list[list[str]]:
    """The data lines of a printed table: first cell ROWSxCOLUMNS."""
    return [line.split() for line in out.splitlines()
            if line.split() and line.split()[0].count("x") == 1 and line.split()[0].replace("x", "").isdigit()]


def test_cli_default_table_includes_the_report_case(capsys):
    assert main(["loft-table", "--samples", "33", "32"]) == 0
    table = table_rows(capsys.readouterr().out)
    assert len(table) == 13
    assert table[-1][:2] == ["100x100", "99"] and table[-1][9] == "yes"
    assert all(row[9] == "-" for row in table[:-1])


def test_cli_selected_cases_and_errors(capsys):
    assert main(["loft-table", "--grid", "17x16", "--degree", "3", "--degree", "4", "--samples", "17", "16"]) == 0
    assert [row[:2] for row in table_rows(capsys.readouterr().out)] == [["17x16", "3"], ["17x16", "4"]]
    assert main(["loft-table", "--grid", "17x16", "--degree", "20"]) == 2
    assert "--degree" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exit_info:
        main(["loft-table", "--grid", "seventeen"])
    assert exit_info.value.code == 2
    assert "--grid" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exit_info:  # far too large: refused before anything is allocated
        main(["loft-table", "--grid", "100000x100000"])
    assert exit_info.value.code == 2
    assert "--grid" in capsys.readouterr().err
    assert main(["loft-table", "--grid", "17x16", "--samples", "100000", "100000"]) == 2
    assert "--samples" in capsys.readouterr().err
