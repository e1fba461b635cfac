"""Create, perturb and relax a droplet with the add-on, then save, render and report.

Works both ways::

    python examples/relax_droplet.py [options]                   # the bpy module (pip install bpy)
    blender -b -P examples/relax_droplet.py -- [options]          # a Blender binary, in background

It uses the droplet add-on as installed in the current Blender profile (the extension
bl_ext.user_default.droplet, or the legacy add-on "droplet"); ``--dev`` uses the repository's
sources instead. Writes, into ``--out`` (default ./out):

- droplet.blend   the scene, with the droplet's whole state on its object (reopen, relax further);
- droplet.png     a Workbench render showing the curvature colours;
- summary.json    settings, solver outcome and the final diagnostics (full precision);
- history.csv     one row per solver step (the add-on's droplet.export_history).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
import time
from pathlib import Path

import bpy

HERE = Path(__file__).resolve().parent
MODULES = ("bl_ext.user_default.droplet", "droplet")


def arguments(argv: list[str]) -> argparse.Namespace:
    p = argparse.ArgumentParser(prog="relax_droplet.py", description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, default=Path("out"), help="output folder (default ./out)")
    p.add_argument("--shape", choices=("cap", "dome"), default="cap")
    p.add_argument("--grid", type=int, default=32)
    p.add_argument("--degree", type=int, default=3)
    p.add_argument("--base-radius", type=float, default=1.0)
    p.add_argument("--volume", type=float, default=None, help="liquid volume (default: the hemisphere's)")
    p.add_argument("--contact-angle", type=float, default=None, help="starting contact angle, degrees")
    p.add_argument("--perturb", choices=("bump", "random", "none"), default="bump")
    p.add_argument("--amplitude", type=float, default=0.08)
    p.add_argument("--width", type=float, default=0.35)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--contact-line", choices=("pinned", "free"), default="pinned")
    p.add_argument("--young-angle", type=float, default=90.0, help="degrees")
    p.add_argument("--gravity", type=float, default=3.0, help="G = rho g / gamma (1/length^2)")
    p.add_argument("--method", choices=("default", "seed"), default="default")
    p.add_argument("--max-steps", type=int, default=500)
    p.add_argument("--tol", type=float, default=1e-7)
    p.add_argument("--curvature", choices=("mean", "gaussian", "k1", "k2"), default="mean")
    p.add_argument("--resolution", type=int, nargs=2, default=(960, 720), metavar=("W", "H"))
    p.add_argument("--dev", action="store_true",
                   help="use the repository's add-on and engine, not an installed one")
    return p.parse_args(argv)


def script_arguments() -> list[str]:
    if "--" in sys.argv:
        return sys.argv[sys.argv.index("--") + 1:]
    if sys.argv and Path(sys.argv[0]).resolve() == Path(__file__).resolve():
        return sys.argv[1:]  # python examples/relax_droplet.py ...
    return []


def enable_addon(dev: bool) -> str:
    """Enable the add-on; return the package its engine lives in."""
    if dev:
        return _link_repository()
    import addon_utils
    known = {mod.__name__ for mod in addon_utils.modules()}
    for name in MODULES:
        if name in known:
            if addon_utils.enable(name, default_set=True) is not None and hasattr(bpy.types,
                                                                                  "DROPLET_OT_create"):
                return name
    raise SystemExit("relax_droplet.py: the droplet add-on is not installed in this Blender profile. Install "
                     "dist/droplet-*.zip (Blender 4.2+) or dist/droplet-legacy-*.zip (3.4-4.1), point "
                     "BLENDER_USER_RESOURCES at a profile that has it, or pass --dev")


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


def main() -> int:
    args = arguments(script_arguments())
    bpy.ops.wm.read_homefile(use_empty=True)
    package = enable_addon(args.dev)
    engine = sys.modules.get(f"{package}.engine.droplet") or __import__(f"{package}.engine.droplet",
                                                                        fromlist=["x"])
    out = args.out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    build_scene(args)

    create = dict(shape=args.shape.upper(), grid=args.grid, degree=args.degree, base_radius=args.base_radius)
    if args.volume is not None:
        create.update(size_by="VOLUME", volume=args.volume)
    elif args.contact_angle is not None:
        create.update(size_by="ANGLE", contact_angle=math.radians(args.contact_angle))
    bpy.ops.droplet.create(**create)
    obj = bpy.context.active_object
    obj.droplet.curvature_kind = args.curvature.upper()
    if args.perturb != "none":
        bpy.ops.droplet.perturb(kind=args.perturb.upper(), amplitude=args.amplitude, width=args.width,
                                seed=args.seed)
    start_energy = obj.droplet.energy
    t0 = time.perf_counter()
    bpy.ops.droplet.relax(method=args.method.upper(), contact_line=args.contact_line.upper(),
                          young_angle=math.radians(args.young_angle), gravity=args.gravity,
                          tolerance=args.tol, max_steps=args.max_steps)
    relax_s = time.perf_counter() - t0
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
        "blender": bpy.app.version_string, "addon": package, "settings": vars(args) | {"out": str(out)},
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
    shape = f"{args.shape} {args.grid} x {args.grid}, degree {args.degree}, base radius {args.base_radius}"
    print(f"case: {shape}, target volume {drop.physics.volume:.6g}, perturbed ({args.perturb}, amplitude "
          f"{args.amplitude}), {args.contact_line} contact line, Young angle {args.young_angle} deg, "
          f"gravity G = {args.gravity}, method {args.method}")
    print(f"droplet: {summary['message']} after {summary['steps']} steps ({relax_s:.2f} s in Blender)")
    print(f"  volume {d['volume']:.10g} (relative error {d['volume_rel_error']:.1e}), "
          f"energy {d['energy']:.10g}")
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
    return 0


if __name__ == "__main__":
    try:
        code = main()
    except RuntimeError as exc:  # an operator's report (bad value, damaged state): one clear line
        print(f"relax_droplet.py: error: {str(exc).strip().removeprefix('Error: ')}", file=sys.stderr)
        code = 2
    if code:
        sys.exit(code)  # also ends a `blender -b -P` run with this exit status
