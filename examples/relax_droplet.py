"""Create, perturb and relax a droplet with the add-on, then save, render and report.

Works both ways::

    python examples/relax_droplet.py [options]                   # the bpy module (pip install bpy)
    blender -b -P examples/relax_droplet.py -- [options]          # a Blender binary, in background

It uses the droplet add-on as installed in the current Blender profile (the extension
bl_ext.user_default.droplet, or the legacy add-on "droplet"); ``--install ZIP`` installs a zip
there first, ``--dev`` uses the repository's sources instead. Writes, into ``--out``:

- droplet.blend   the scene, with the droplet's whole state on its object (reopen, relax further);
- droplet.png     a Workbench render showing the curvature colours;
- summary.json    settings, solver outcome and the final diagnostics (full precision);
- history.csv     one row per solver step (the add-on's droplet.export_history).

Angles on the command line are degrees, as in ``python -m engine relax``; the script hands them to
Blender in radians.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile
import time
from pathlib import Path

import bpy

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
MODULES = ("bl_ext.user_default.droplet", "droplet")
PROG = "relax_droplet.py"
SOLVER_DEFAULTS = {"default": (500, 1e-7), "seed": (20000, 1e-4)}  # (max steps, tolerance), as the CLI's


class ScriptError(Exception):
    """Bad input or setup: one line on stderr, exit status 2."""


def arguments(argv: list[str]) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        prog=PROG, formatter_class=argparse.ArgumentDefaultsHelpFormatter,
        description=__doc__.splitlines()[0],
        epilog="Defaults are those of `python -m engine relax` where it has the option, except: the contact "
               "line (the CLI has no default), the size (the CLI needs --volume; here a unit hemisphere) "
               "and the perturbation (the CLI starts unperturbed; here a bump, to have something to relax). "
               "`make demo` adds --gravity 3. Exit status as the CLI's: 0 converged, 2 bad input, 3 stopped "
               "without converging (the files are still written).")
    p.add_argument("--out", type=Path, default=Path("out"), help="output folder")
    p.add_argument("--shape", choices=("cap", "dome"), default="cap",
                   help="spherical cap on a polar grid, or the report's quartic dome")
    p.add_argument("--grid", type=int, default=32, help="grid size N (N x N data points), 6 to 256")
    p.add_argument("--degree", type=int, default=3, help="NURBS degree in both directions (3 to 5 advised)")
    p.add_argument("--base-radius", type=float, default=None,
                   help="base radius (dome: half width); unset: 1, or what --volume and --contact-angle "
                        "together give")
    p.add_argument("--volume", type=float, default=None, help="liquid volume; unset: the hemisphere's")
    p.add_argument("--contact-angle", type=float, default=None,
                   help="starting contact angle of the cap in degrees (with --volume: the base radius follows)")
    p.add_argument("--perturb", choices=("bump", "random", "none"), default="bump",
                   help="how the start is perturbed (the CLI's --perturb AMP is --perturb random "
                        "--amplitude AMP here)")
    p.add_argument("--amplitude", type=float, default=0.08, help="perturbation amplitude along the normals")
    p.add_argument("--width", type=float, default=0.35, help="width of the bump")
    p.add_argument("--seed", type=int, default=0, help="random seed of --perturb random")
    p.add_argument("--contact-line", choices=("pinned", "free"), default="pinned",
                   help="pinned or free to slide (the CLI requires it)")
    p.add_argument("--young-angle", type=float, default=90.0, help="Young contact angle in degrees, 1 to 179")
    p.add_argument("--gravity", type=float, default=0.0, help="G = rho g / gamma in 1/length^2, -100 to 100")
    p.add_argument("--method", choices=("default", "seed"), default="default",
                   help="the constrained quasi-Newton solver, or the seed report's operator pair")
    p.add_argument("--max-steps", type=int, default=None, help="step limit (unset: 500; seed method 20000)")
    p.add_argument("--tol", type=float, default=None,
                   help="convergence tolerance (unset: 1e-7; seed method 1e-4)")
    p.add_argument("--curvature", choices=("mean", "gaussian", "k1", "k2"), default="mean",
                   help="which curvature the colours show")
    p.add_argument("--resolution", type=int, nargs=2, default=(960, 720), metavar=("W", "H"),
                   help="size of the rendered picture in pixels")
    p.add_argument("--install", type=Path, default=None, metavar="ZIP",
                   help="first install this zip (dist/droplet-*.zip or the legacy zip) into the current "
                        "profile, as addon_build.install does")
    p.add_argument("--dev", action="store_true",
                   help="use the repository's add-on and engine, not an installed one")
    args = p.parse_args(argv)
    sized = [name for name in ("base_radius", "volume", "contact_angle") if getattr(args, name) is not None]
    if len(sized) == 3:
        p.error("--base-radius, --volume and --contact-angle: give at most two (they fix the cap together)")
    if args.contact_angle is not None and args.shape == "dome":
        p.error("--contact-angle: a quartic dome is sized by --base-radius (half width) and --volume")
    max_steps, tol = SOLVER_DEFAULTS[args.method]
    args.max_steps = max_steps if args.max_steps is None else args.max_steps
    args.tol = tol if args.tol is None else args.tol
    return args


def script_arguments() -> list[str]:
    if "--" in sys.argv:
        return sys.argv[sys.argv.index("--") + 1:]
    if sys.argv and Path(sys.argv[0]).resolve() == Path(__file__).resolve():
        return sys.argv[1:]  # python examples/relax_droplet.py ...
    return []


def enable_addon(dev: bool, zip_path: Path | None = None) -> str:
    """Enable the add-on (installing ``zip_path`` first if given); return the package its engine lives in."""
    if dev:
        return _link_repository()
    import addon_utils
    if zip_path is not None:
        sys.path.insert(0, str(ROOT))
        from addon_build.install import InstallError, install_here
        try:
            install_here(zip_path.resolve())
        except InstallError as exc:
            raise ScriptError(f"--install: {str(exc).removeprefix('install: ')}") from None
    known = {mod.__name__ for mod in addon_utils.modules()}
    for name in MODULES:
        if name in known:
            if addon_utils.enable(name, default_set=True) is not None and hasattr(bpy.types,
                                                                                  "DROPLET_OT_create"):
                return name
    raise ScriptError(f"the droplet add-on is not installed in this Blender profile ({profile_text()}). "
                      f"Install it and run: {install_command()} (or point BLENDER_USER_RESOURCES at a profile "
                      "that has it, or pass --dev to use the repository's sources)")


def profile_text() -> str:
    where = os.environ.get("BLENDER_USER_RESOURCES")
    return f"BLENDER_USER_RESOURCES={where}" if where else f"the default profile, {bpy.utils.resource_path('USER')}"


def install_command() -> str:
    """This very command with ``--install`` and the zip this Blender takes (as `make extension` names it)."""
    import platform
    legacy = bpy.app.version < (4, 2, 0)
    machine = {"x86_64": "x64", "amd64": "x64", "arm64": "arm64", "aarch64": "arm64"}.get(
        platform.machine().lower(), "x64")
    system = {"linux": "linux", "darwin": "macos", "win32": "windows"}.get(sys.platform, "linux")
    found = sorted((ROOT / "dist").glob("droplet-legacy-*.zip" if legacy else f"droplet-*-{system}_{machine}.zip"))
    found = [z for z in found if legacy or "legacy" not in z.name]
    zip_path = found[-1] if found else ROOT / "dist" / (
        "droplet-legacy-VERSION.zip" if legacy else f"droplet-VERSION-{system}_{machine}.zip")
    build = "" if found else "make extension && "
    rest = " ".join(script_arguments())
    if bpy.app.binary_path and Path(bpy.app.binary_path).name.startswith("blender"):
        return f"{build}{bpy.app.binary_path} -b -P {Path(__file__)} -- --install {zip_path} {rest}".rstrip()
    return f"{build}{sys.executable} {Path(__file__)} --install {zip_path} {rest}".rstrip()


def output_folder(path: Path) -> Path:
    """``path`` resolved and created, checked writable (ScriptError in one line otherwise)."""
    out = path.expanduser().resolve()
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = tempfile.NamedTemporaryFile(dir=out, prefix=".write-test-", delete=True)
        probe.close()
    except OSError as exc:
        raise ScriptError(f"--out: cannot write into {out} ({exc.strerror or exc})") from None
    return out


def _link_repository() -> str:
    """A package 'droplet_dev' made of links to the repository's sources (the same layout the zips have)."""
    root = HERE.parent
    package = Path(tempfile.mkdtemp(prefix="droplet_dev_")) / "droplet_dev"
    package.mkdir()
    (package / "__init__.py").symlink_to(root / "addon_build" / "root_init.py")
    for name in ("droplet_addon", "engine"):
        (package / name).symlink_to(root / name)
    sys.path.insert(0, str(package.parent))
    import droplet_dev
    droplet_dev.register()
    return "droplet_dev"


def build_scene(args) -> None:
    """Substrate, camera and Workbench settings for a picture of the curvature colours."""
    scene = bpy.context.scene
    bpy.ops.mesh.primitive_plane_add(size=40.0, location=(0.0, 0.0, -0.001))
    bpy.context.active_object.name = "Substrate"
    cam_data = bpy.data.cameras.new("Camera")
    cam = bpy.data.objects.new("Camera", cam_data)
    scene.collection.objects.link(cam)
    cam.location = (2.7, -2.7, 1.55)
    direction = (-cam.location[0], -cam.location[1], 0.3 - cam.location[2])
    cam.rotation_euler = _look_along(direction)
    cam_data.lens = 45
    world = bpy.data.worlds.new("Droplet World")
    world.color = (0.05, 0.055, 0.065)
    scene.world = world
    scene.camera = cam
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.render.resolution_x, scene.render.resolution_y = args.resolution
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    shading = scene.display.shading
    shading.light = "STUDIO"
    shading.color_type = "VERTEX"
    shading.show_shadows = True
    shading.show_cavity = False


def _look_along(d):
    """Euler angles that point a camera (looking down its -Z) along direction d."""
    from mathutils import Vector
    return Vector(d).to_track_quat("-Z", "Y").to_euler()


def cap_options(args) -> dict:
    """droplet.create's options for the size asked for (angles in radians)."""
    create = dict(shape=args.shape.upper(), grid=args.grid, degree=args.degree)
    if args.base_radius is not None:
        create["base_radius"] = args.base_radius
    if args.volume is not None and args.contact_angle is not None:
        create.update(size_by="VOLUME_ANGLE", volume=args.volume, contact_angle=math.radians(args.contact_angle))
    elif args.volume is not None:
        create.update(size_by="VOLUME", volume=args.volume)
    elif args.contact_angle is not None:
        create.update(size_by="ANGLE", contact_angle=math.radians(args.contact_angle))
    return create


def main() -> int:
    args = arguments(script_arguments())
    out = output_folder(args.out)
    bpy.ops.wm.read_homefile(use_empty=True)
    package = enable_addon(args.dev, args.install)
    engine = sys.modules.get(f"{package}.engine.droplet") or __import__(f"{package}.engine.droplet",
                                                                        fromlist=["x"])
    build_scene(args)

    bpy.ops.droplet.create(**cap_options(args))
    obj = bpy.context.active_object
    obj.droplet.curvature_kind = args.curvature.upper()
    if args.perturb != "none":
        bpy.ops.droplet.perturb(kind=args.perturb.upper(), amplitude=args.amplitude, width=args.width,
                                seed=args.seed)
    physics = dict(contact_line=args.contact_line.upper(), young_angle=math.radians(args.young_angle),
                   gravity=args.gravity)
    start_state = obj.droplet.state
    t0 = time.perf_counter()
    bpy.ops.droplet.relax(method=args.method.upper(), tolerance=args.tol, max_steps=args.max_steps, **physics)
    relax_s = time.perf_counter() - t0
    s = obj.droplet  # the start's energy with the physics the run used (gravity and wetting included),
    start = engine.droplet_from_json(start_state).with_physics(  # on the final diagnostics' quadrature
        contact_line=s.contact_line.lower(), young_angle=math.degrees(s.young_angle), gravity=s.gravity)
    start_energy = engine.diagnose(start).energy
    cage = obj.droplet.partner
    if cage is not None:
        cage.hide_set(True)

    blend = out / "droplet.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(blend))
    png = out / "droplet.png"
    bpy.context.scene.render.filepath = str(png)
    bpy.ops.render.render(write_still=True)
    history = out / "history.csv"
    bpy.ops.droplet.export_history(filepath=str(history))

    drop = engine.droplet_from_json(obj.droplet.state)
    diagnostics = engine.diagnose(drop).as_dict()
    summary = {
        "blender": bpy.app.version_string, "addon": package,
        "settings": vars(args) | {"out": str(out), "install": args.install and str(args.install)},
        "steps": obj.droplet.steps, "converged": obj.droplet.converged, "message": obj.droplet.message,
        "relax_wall_s": relax_s, "start_energy": start_energy,
        "legend": {"kind": obj.droplet.legend_kind, "low": obj.droplet.legend_low,
                   "mean": obj.droplet.legend_center, "high": obj.droplet.legend_high},
        "diagnostics": diagnostics,
        "files": {"blend": str(blend), "png": str(png), "history": str(history)},
    }
    summary["settings"]["resolution"] = list(args.resolution)
    (out / "summary.json").write_text(json.dumps(summary, indent=1, default=str))
    d = diagnostics
    size = (f"base radius {d['base_radius']['mean']:.6g}" if args.shape == "cap"
            else f"half width {args.base_radius or 1.0}")
    shape = f"{args.shape} {args.grid} x {args.grid}, degree {args.degree}, {size}"
    perturbed = f"perturbed ({args.perturb}, amplitude {args.amplitude})" if args.perturb != "none" else "unperturbed"
    print(f"case: {shape}, target volume {drop.physics.volume:.6g}, {perturbed}, {args.contact_line} contact "
          f"line, Young angle {args.young_angle} deg, gravity G = {args.gravity}, method {args.method}")
    print(f"droplet: {summary['message']} after {summary['steps']} steps ({relax_s:.2f} s in Blender)")
    print(f"  energy {start_energy:.10g} at the start -> {d['energy']:.10g}; volume {d['volume']:.10g} "
          f"(relative error {d['volume_rel_error']:.1e})")
    print(f"  apex height {d['apex_height']:.6f}, base radius {d['base_radius']['mean']:.6f}, contact angle "
          f"{d['contact_angle_deg']['mean']:.4f} deg (min {d['contact_angle_deg']['min']:.4f}, "
          f"max {d['contact_angle_deg']['max']:.4f})")
    print(f"  mean curvature {d['mean_curvature']['mean']:.6f} (cv {d['mean_curvature']['cv']:.2e}); "
          "colours: "
          f"{summary['legend']['kind']} curvature {summary['legend']['low']:.4g} (blue) .. "
          f"{summary['legend']['high']:.4g} (red)")
    for label, path in (("scene", blend), ("picture", png), ("summary", out / "summary.json"),
                        ("history", history)):
        print(f"  {label:8s} {path}")
    return 0 if obj.droplet.converged else 3  # as the command line: 3 = ran, did not converge


if __name__ == "__main__":
    try:
        code = main()
    except ScriptError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        code = 2
    except RuntimeError as exc:  # an operator's report (bad value, damaged state): one clear line
        print(f"{PROG}: error: {str(exc).strip().removeprefix('Error: ')}", file=sys.stderr)
        code = 2
    if code:
        sys.exit(code)  # also ends a `blender -b -P` run with this exit status
