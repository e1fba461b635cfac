"""The README's Blender section runs as written: its Python snippets in a fresh bpy process with the
add-on installed, and the bpy module's install-then-run recipe line by line in a shell (with HOME
in a temporary folder, so ``~/droplet-profile`` lands there). So the docs cannot rot."""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import tomllib

import pytest

from addon_helpers import ROOT

pytestmark = pytest.mark.bpy

README = (ROOT / "README.md").read_text()
SECTION = README[README.index("## Blender add-on"):README.index("## Engine")]
PYTHON_SNIPPETS = re.findall(r"```python\n(.*?)```", SECTION, re.S)
SHELL_BLOCKS = re.findall(r"```sh\n(.*?)```", SECTION, re.S)
VERSION = tomllib.loads((ROOT / "blender_manifest.toml").read_text())["version"]


def test_the_section_has_its_snippets_and_names_the_zips_of_this_version():
    assert PYTHON_SNIPPETS and any("bpy.ops.droplet.create" in s for s in PYTHON_SNIPPETS)
    names = set(re.findall(r"droplet-(?:legacy-)?\d+\.\d+\.\d+", SECTION))
    assert names == {f"droplet-{VERSION}", f"droplet-legacy-{VERSION}"}, names


@pytest.mark.parametrize("index", range(len(PYTHON_SNIPPETS)))
def test_python_snippet_runs_as_written(profile, tmp_path, index):
    env = dict(os.environ, BLENDER_USER_RESOURCES=str(profile))
    proc = subprocess.run([sys.executable, "-c", PYTHON_SNIPPETS[index]], env=env, cwd=tmp_path,
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0 and "Traceback" not in proc.stderr, proc.stdout[-3000:] + proc.stderr[-3000:]
    if "young_angle=math.radians(60)" in PYTHON_SNIPPETS[index]:
        # the first line it prints: the contact angle (degrees), steps, converged
        angle, steps, converged = next(line for line in proc.stdout.splitlines()
                                       if re.match(r"^\d+\.\d+ \d+ (True|False)$", line)).split()
        assert float(angle) == pytest.approx(60.0, abs=0.05) and int(steps) > 0 and converged == "True"


def recipe(comment: str) -> list[str]:
    """The command lines under the comment that starts with ``comment`` in a shell block."""
    for block in SHELL_BLOCKS:
        lines = block.splitlines()
        for k, line in enumerate(lines):
            if line.startswith(f"# {comment}"):
                out = []
                for command in lines[k + 1:]:
                    if not command.strip() or command.startswith("#"):
                        break
                    out.append(command)
                return out
    raise AssertionError(f"no recipe '# {comment}' in the README's Blender section")


def test_the_bpy_module_recipe_runs_as_written(tmp_path):
    lines = recipe("the bpy module")
    assert len(lines) == 2 and lines[0].startswith("python -m addon_build.install")
    work = tmp_path / "work"
    work.mkdir()
    for name in ("dist", "examples", "addon_build"):  # the repository's, seen from a scratch folder
        (work / name).symlink_to(ROOT / name)
    bin_dir = os.path.dirname(sys.executable)  # `python` is the venv's, the one with bpy
    env = dict(os.environ, HOME=str(tmp_path), PATH=f"{bin_dir}{os.pathsep}{os.environ['PATH']}")
    env.pop("BLENDER_USER_RESOURCES", None)
    for line in lines:
        proc = subprocess.run(["bash", "-c", line + " --grid 12 --resolution 64 48" if "relax_droplet" in line
                               else line], env=env, cwd=work, capture_output=True, text=True, timeout=600)
        assert proc.returncode == 0, line + "\n" + proc.stdout[-3000:] + proc.stderr[-3000:]
    summary = json.loads((work / "out" / "summary.json").read_text())
    assert summary["addon"] == "bl_ext.user_default.droplet" and summary["converged"]
    assert (tmp_path / "droplet-profile" / "extensions" / "user_default" / "droplet").is_dir()


def test_the_binary_recipe_is_the_one_the_window_test_runs():
    """The Blender-binary lines are what tests/gui runs with Debian's Blender (3.4: the legacy zip)."""
    lines = recipe("a Blender 4.2+ binary")
    assert lines[0].startswith("blender -b -P addon_build/install.py -- dist/droplet-")
    assert lines[1].startswith("blender -b -P examples/relax_droplet.py -- --out")
    gui = (ROOT / "tests" / "gui" / "test_gui_window.py").read_text()
    assert '"-P", str(ROOT / "addon_build" / "install.py"), "--", str(zip_path)' in gui
    assert '"blender", "-b", "-P", str(ROOT / "examples" / "relax_droplet.py"), "--"' in gui
