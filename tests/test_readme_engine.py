"""The README's engine and solver snippets run as written and print what their comments say."""
import contextlib
import io
import re
from pathlib import Path

README = (Path(__file__).resolve().parent.parent / "README.md").read_text()


def section(title: str) -> str:
    start = README.index(f"\n## {title}\n")
    end = README.find("\n## ", start + 1)
    return README[start:end if end > 0 else None]


def python_blocks(text: str) -> list[str]:
    return re.findall(r"```python\n(.*?)```", text, re.S)


def run(code: str) -> list[str]:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README.md", "exec"), {})
    return out.getvalue().splitlines()


def test_engine_snippet():
    (code,) = python_blocks(section("Engine"))
    lines = run(code)
    assert abs(float(lines[0]) - -4.2e-06) < 0.05e-6
    normal = [float(x) for x in lines[1].strip("[] ").split()]
    assert abs(normal[2] - 1) < 1e-14 and max(map(abs, normal[:2])) < 1e-14  # "(0, 0, 1) to rounding"
    assert abs(float(lines[2]) - 0.5) < 1e-14


def test_solver_snippet_prints_the_free_cap():
    (code,) = python_blocks(section("Solver"))
    lines = run(code)
    a, h, theta, energy = map(float, lines[0].split())
    quoted = re.search(r"# (\S+)\.\.\. (\S+)\.\.\. (\S+)\.\.\. (\S+)\.\.\.", code).groups()
    for value, text in zip((a, h, theta, energy), quoted):
        assert f"{value:.12f}".startswith(text), (value, text)
    assert lines[1].startswith("True converged") and lines[1].endswith("[]")
