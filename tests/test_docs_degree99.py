"""docs/degree99.md quotes what the code prints: its generated tables against a fresh measurement.

The tables are written by ``python -m bench degree99 --write-doc docs/degree99.md``; if the code's
numbers change, this fails until the doc is regenerated. Tolerance: one unit in the last printed
digit; entries below 1e-11 (rounding level for the doc's purpose) within a factor of 10, since
their digits depend on the BLAS build and the evaluation order. The rows at degree 31 and up are
rounding noise (the doc says so): only their flag and their size are checked. The 60-digit block (minutes of mpmath) is not re-measured here.
"""
import math
import re
from pathlib import Path

import pytest

from bench.degree99 import APEX_CASES, SAMPLES, apex_row, block_pattern, float64_cells
from engine.loft.report import hemisphere_row

DOC = Path(__file__).resolve().parent.parent / "docs" / "degree99.md"


def block_rows(name: str) -> list[list[str]]:
    match = block_pattern(name).search(DOC.read_text())
    assert match, f"docs/degree99.md has no generated block {name!r}"
    lines = [l for l in match.group(2).splitlines() if l.startswith("|")][2:]  # header and alignment out
    return [[c.strip().strip("*") for c in l.strip("|").split("|")] for l in lines]


def agrees(doc: str, code: str) -> bool:
    """``doc`` and ``code`` (same format) within one unit of the doc's last digit (see the module)."""
    if doc == code or not re.fullmatch(r"[+-]?\d\.\de[+-]\d\d", doc):
        return doc == code
    a, b = float(doc), float(code)
    if max(abs(a), abs(b)) < 1e-11:
        return abs(b) <= 10 * abs(a) and abs(a) <= 10 * abs(b)
    unit = 10.0 ** (int(doc.split("e")[1]) - 1)
    return abs(a - b) <= 1.0001 * unit


def check_row(doc_row: list[str], code_row: list[str]) -> None:
    bad = [(d, c) for d, c in zip(doc_row, code_row) if not agrees(d, c)]
    assert not bad, f"docs/degree99.md row {doc_row[:2]} disagrees with the code (doc, code): {bad}; " \
                    "regenerate it with python -m bench degree99 --write-doc docs/degree99.md"


def test_agreement_rule():
    assert agrees("4.4e-08", "4.5e-08") and not agrees("4.4e-08", "4.6e-08")
    assert agrees("8.4e-14", "1.2e-13") and agrees("8.4e-15", "3.1e-15") and not agrees("8.4e-15", "3e-16")
    assert not agrees("9.0e-08", "8.4e-14") and not agrees("2.0e-11", "2.2e-11")  # the stale apex normal
    assert agrees("-", "-") and not agrees("-", "yes")


def doc_float64() -> dict[int, list[str]]:
    rows = {int(r[0]): r for r in block_rows("float64")}
    assert sorted(rows) == [3, 4, 5, 7, 11, 15, 21, 31, 51, 75, 99]
    return rows


@pytest.mark.parametrize("degree", [3, 4, 5, 7])
def test_float64_rows_of_the_low_degrees(degree):
    check_row(doc_float64()[degree], [c.strip("*") for c in float64_cells(hemisphere_row(100, 100, degree, SAMPLES))])


@pytest.mark.slow
@pytest.mark.parametrize("degree", [11, 15, 21])
def test_float64_rows_up_to_the_warning(degree):
    check_row(doc_float64()[degree], [c.strip("*") for c in float64_cells(hemisphere_row(100, 100, degree, SAMPLES))])


@pytest.mark.slow
def test_degree_99_is_flagged_and_misses_its_data_in_the_doc_and_the_code():
    doc = doc_float64()[99]
    code = hemisphere_row(100, 100, 99, SAMPLES)
    assert doc[-1] == "yes" and code.ill_conditioned
    assert float(doc[5]) > 1 and code.residual > 1  # misses data points of size 1 by more than 1
    assert float(doc[6]) > 1e16 and code.condition_u > 1e16


def test_apex_table():
    rows = {(r[0], int(r[1])): r for r in block_rows("apex")}
    assert len(rows) == len(APEX_CASES)
    for m, n, p in APEX_CASES:
        check_row(rows[(f"{m} x {n}", p)], [f"{m} x {n}", str(p)] + [f"{x:.1e}" for x in apex_row(m, n, p)])


def test_the_doc_quotes_no_number_of_a_stale_run():
    """The prose's former claims: apex normals off by the slope (they are limits, exact to rounding)."""
    text = DOC.read_text()
    assert "9e-8 (100 x 100" not in text and "differ from (0, 0, 1) by that slope" not in text
    apex = {(r[0], int(r[1])): r for r in block_rows("apex")}
    assert all(float(r[3]) < 1e-12 for r in apex.values())
    assert not math.isnan(float(doc_float64()[3][3]))
