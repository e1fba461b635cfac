"""The engine installs with pip under its import name and runs from any folder.

``pip install .`` builds a wheel (setup.py maps engine/ to ``nurbs_droplet``) and installs it; this
test does the same in two steps, offline: the wheel is built from a copy of the sources with the
test environment's setuptools (no build isolation, no index), then pip installs it into a fresh
virtual environment that sees numpy and scipy through a .pth file. The installed package is then
imported, and its command line run, from an empty folder, where the repository's ``engine`` is not
importable.
"""
import ast
import re
import json
import os
import shutil
import subprocess
import sys
import sysconfig
import tomllib
import venv
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
NAME = "nurbs_droplet"


def _run(cmd, cwd, env=None, timeout=120):
    proc = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert proc.returncode == 0, f"{cmd} failed:\n{proc.stdout}\n{proc.stderr}"
    return proc


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    src = tmp_path_factory.mktemp("src")
    for name in ("pyproject.toml", "setup.py", "README.md", "LICENSE"):
        shutil.copyfile(ROOT / name, src / name)
    shutil.copytree(ROOT / "engine", src / "engine", ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    out = tmp_path_factory.mktemp("wheel")
    _run([sys.executable, "-m", "pip", "wheel", "--no-build-isolation", "--no-deps", "--no-index",
          "--disable-pip-version-check", "-q", str(src), "-w", str(out)], cwd=src)
    (path,) = out.glob("*.whl")
    return path


@pytest.fixture(scope="module")
def installed(wheel, tmp_path_factory) -> Path:
    """The python of a fresh venv (no pip of its own) with the wheel installed by pip."""
    env_dir = tmp_path_factory.mktemp("venv")
    venv.EnvBuilder(with_pip=False).create(env_dir)
    python = env_dir / "bin" / "python"
    site = Path(_run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                     cwd=env_dir).stdout.strip())
    # numpy, scipy and threadpoolctl from the test environment, after the venv's own packages
    (site / "shared.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    _run([sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "--no-index",
          "--disable-pip-version-check", "-q", str(wheel)], cwd=env_dir)
    return python


def test_wheel_holds_every_engine_module_under_the_import_name(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    expected = {f"{NAME}/{p.relative_to(ROOT / 'engine').as_posix()}" for p in (ROOT / "engine").rglob("*.py")
                if "__pycache__" not in p.parts}
    assert expected <= names, sorted(expected - names)
    assert not any(n.startswith(("engine/", "droplet_addon/", "tests/")) for n in names)
    meta = next(n for n in names if n.endswith(".dist-info/METADATA"))
    text = zipfile.ZipFile(wheel).read(meta).decode()
    assert "License-Expression: GPL-3.0-or-later" in text
    assert any(n.endswith("licenses/LICENSE") for n in names)


def test_import_and_command_line_from_another_folder(installed, tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    code = (f"import {NAME}, {NAME}.droplet as d, numpy as np; "
            "s = d.relax(d.spherical_cap(12, contact_line='pinned', base_radius=1.0, volume=1.0)); "
            f"print({NAME}.__file__, {NAME}.__version__, s.converged, d.Stepper.__module__)")
    out = _run([str(installed), "-c", code], cwd=tmp_path, env=env).stdout.split()
    assert Path(out[0]).is_relative_to(installed.parent.parent), out  # the installed copy, not the repo
    version = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    assert out[1] == version and out[2] == "True" and out[3].startswith(f"{NAME}.droplet.")
    proc = subprocess.run([str(installed), "-m", "engine", "--help"], cwd=tmp_path, env=env,
                          capture_output=True, text=True)
    assert proc.returncode != 0 and "No module named engine" in proc.stderr  # only the new name exists
    relax = _run([str(installed), "-m", NAME, "relax", "--contact-line", "pinned", "--volume", "1",
                  "--grid", "8", "--json"], cwd=tmp_path, env=env)
    assert json.loads(relax.stdout.splitlines()[-1])["converged"] is True
    bad = subprocess.run([str(installed), "-m", NAME, "relax", "--contact-line", "pinned", "--volume", "-1"],
                         cwd=tmp_path, env=env, capture_output=True, text=True)
    assert bad.returncode == 2 and bad.stderr.startswith(f"python -m {NAME} relax: error: volume")


def _absolute_engine_imports(source: str) -> list[int]:
    """Lines of ``import engine...`` / ``from engine... import`` statements (not docstrings)."""
    lines = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ImportFrom) and node.level == 0 and (node.module or "").split(".")[0] == "engine":
            lines.append(node.lineno)
        elif isinstance(node, ast.Import) and any(a.name.split(".")[0] == "engine" for a in node.names):
            lines.append(node.lineno)
    return lines


def test_engine_uses_relative_imports_only():
    assert _absolute_engine_imports("import engine.nurbs\nfrom engine import grids\nfrom . import x") == [1, 2]
    offenders = [f"{p.relative_to(ROOT)}:{line}" for p in (ROOT / "engine").rglob("*.py")
                 for line in _absolute_engine_imports(p.read_text())]
    assert not offenders, offenders


def test_licence_citation_and_versions_agree(tmp_path):
    """One version everywhere; the GPL-3.0 text in LICENSE, shipped in every add-on zip (staged)."""
    import yaml

    from addon_build.stage import stage

    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    manifest = tomllib.loads((ROOT / "blender_manifest.toml").read_text())
    citation = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    engine_version = re.search(r'__version__ = "([^"]+)"', (ROOT / "engine" / "__init__.py").read_text())[1]
    assert project["version"] == manifest["version"] == citation["version"] == engine_version
    licence = (ROOT / "LICENSE").read_text()
    assert "GNU GENERAL PUBLIC LICENSE" in licence and "Version 3, 29 June 2007" in licence
    assert "END OF TERMS AND CONDITIONS" in licence and len(licence) > 30000  # the whole text
    assert project["license"] == citation["license"] == "GPL-3.0-or-later"
    assert manifest["license"] == ["SPDX:GPL-3.0-or-later"]
    titles = [r["title"] for r in citation["references"]]
    assert "NURBS Surface Reconstruction of Point Cloud for Three-Dimensional Dynamic Droplet Modeling" in titles
    assert any(r.get("journal") == "Langmuir" and r["year"] == 2017 for r in citation["references"])
    staged = stage(tmp_path / "legacy", wheels=None)
    assert (staged / "LICENSE").read_text() == licence
