"""Every setting the user can change, as Blender properties with units, ranges and tooltips.

- ``DropletToolSettings`` (``Scene.droplet_tool``): what the next Create and Perturb will do.
- ``DropletSettings`` (``Object.droplet``): one droplet's whole state - the engine's JSON state
  (data points, degree, lofting parameters, physics), the unperturbed start for Reset, the
  history, the solver and display settings, and the latest statistics. Living on the object, it
  is saved with the .blend, undone with the object, and two droplets never share it.

Every angle is in radians (subtype ANGLE: the interface shows degrees), the statistics'
``contact_angle`` included; the engine and its command line take degrees, and the add-on converts
at that one border (``settings``, ``limits.check_angle``, ``records``). Lengths and volumes use
the scene's units. Limits are soft (see ``limits``): operators report out-of-range values.
"""
from __future__ import annotations

import math

import bpy
from bpy.props import (BoolProperty, EnumProperty, FloatProperty, FloatVectorProperty, IntProperty,
                       PointerProperty, StringProperty)

from . import limits

SHAPE_ITEMS = [
    ("CAP", "Spherical Cap", "A spherical cap on a polar grid (apex collapsed, contact line on z = 0); "
                             "90 degrees is the hemisphere"),
    ("DOME", "Quartic Dome", "The report's dome z = h (1 - x^2/a^2)(1 - y^2/a^2) over the square [-a, a]^2"),
]
SIZE_ITEMS = [
    ("HEMISPHERE", "Hemisphere", "A 90 degree cap of the given base radius (dome: height = half width)"),
    ("VOLUME", "Volume", "Base radius and volume fix the cap (dome: half width and volume)"),
    ("ANGLE", "Contact Angle", "Base radius and contact angle fix the cap (caps only)"),
    ("VOLUME_ANGLE", "Volume and Angle", "Volume and contact angle fix the cap; its base radius follows "
                                         "(caps only)"),
]
PERTURB_ITEMS = [
    ("RANDOM", "Random", "Move random data points along the surface normal by up to the amplitude"),
    ("BUMP", "Bump", "A smooth Gaussian bump of the given amplitude and width along the normal"),
    ("SELECTED", "Selected Points", "Move the control-grid vertices selected in Edit Mode along the normal "
                                    "by the amplitude"),
    ("MOVED", "Moved by Hand", "Re-loft through the control-grid vertices as you moved them in Edit Mode"),
]
METHOD_ITEMS = [
    ("DEFAULT", "Equilibrium", "Minimise the energy at exactly constant volume (constrained quasi-Newton)"),
    ("SEED", "Seed Report", "The seed report's operator pair: flattest point out, most curved point in"),
]
CONTACT_LINE_ITEMS = [
    ("PINNED", "Pinned", "The contact line stays where it is"),
    ("FREE", "Free", "The contact line slides on the substrate until the contact angle is the Young angle"),
]
KIND_ITEMS = [
    ("MEAN", "Mean", "Mean curvature H = (k1 + k2) / 2 (1/R on a sphere of radius R)"),
    ("GAUSSIAN", "Gaussian", "Gaussian curvature K = k1 k2 (1/R^2 on a sphere)"),
    ("K1", "Principal k1", "The larger principal curvature"),
    ("K2", "Principal k2", "The smaller principal curvature"),
]
RANGE_ITEMS = [
    ("AUTO", "Automatic", "Blue at the 2nd percentile, white at the mean, red at the 98th percentile of the "
                          "shown field (a few spikes do not wash out the rest), widened to at least +-0.1 % "
                          "of the mean"),
    ("FIXED", "Fixed", "Blue at Low, red at High (white at the mean); values outside saturate"),
]
ROLE_ITEMS = [
    ("NONE", "None", "Not a droplet"),
    ("SURFACE", "Surface", "The tessellated NURBS surface of a droplet (holds its state)"),
    ("CAGE", "Control Grid", "The data points of a droplet, as a mesh you may edit"),
]


def _surface(settings):
    """The droplet surface object these settings belong to, else None (a control grid, a scene)."""
    obj = settings.id_data
    return obj if isinstance(obj, bpy.types.Object) and settings.role == "SURFACE" else None


def _recolor(self, context) -> None:
    from . import mesh_io  # late: avoids an import cycle at registration
    obj = _surface(self)
    if obj is not None:
        mesh_io.recolor(obj)


def _reshow(self, context) -> None:
    """A new mesh resolution: tessellate the droplet again (not under a running relaxation, whose
    cancel restores the mesh it had; the panel greys the field out meanwhile)."""
    from . import display, running, store  # late: avoids an import cycle at registration
    from .operators.common import USER_ERRORS
    obj = _surface(self)
    if obj is None or running.session_of(obj) is not None:
        return
    try:
        display.show(obj, store.load(obj))
    except USER_ERRORS as exc:  # no operator to report to: the Run panel shows the message
        self.message = str(exc)


def _get_tolerance_log10(self) -> float:
    return math.log10(max(self.tolerance, 1e-300))


def _set_tolerance_log10(self, value: float) -> None:
    self.tolerance = 10.0 ** value


def create_properties() -> dict:
    """Options of a new droplet (Scene.droplet_tool and the droplet.create operator)."""
    return {
        "shape": EnumProperty(name="Shape", items=SHAPE_ITEMS, default="CAP",
                              description="Starting shape of a new droplet"),
        "grid": IntProperty(name="Grid", default=32, soft_min=limits.GRID[0], soft_max=limits.GRID[1],
                            description=f"Data points per direction ({limits.GRID[0]} to {limits.GRID[1]}); "
                                        "a polar grid has this many rows and columns"),
        "degree": IntProperty(name="Degree", default=3, soft_min=limits.DEGREE[0], soft_max=limits.DEGREE[1],
                              description="Degree of the lofted NURBS in both directions, 1 to 9 and "
                                          "below the grid size (3 to 5 recommended)"),
        "size_by": EnumProperty(name="Size By", items=SIZE_ITEMS, default="HEMISPHERE",
                                description="Which numbers fix the starting shape"),
        "base_radius": FloatProperty(name="Base Radius", default=1.0, soft_min=0.01, soft_max=100.0,
                                     subtype="DISTANCE", unit="LENGTH",
                                     description="Radius of the wetted base (dome: half width of the "
                                                 "square), > 0"),
        "volume": FloatProperty(name="Volume", default=1.0, soft_min=1e-6, soft_max=1e6, unit="VOLUME",
                                description="Liquid volume (> 0), kept exactly by the solver"),
        "contact_angle": FloatProperty(name="Contact Angle", default=math.radians(90.0), subtype="ANGLE",
                                       soft_min=math.radians(limits.CONTACT_ANGLE_DEG[0]),
                                       soft_max=math.radians(limits.CONTACT_ANGLE_DEG[1]),
                                       description="Starting contact angle of the cap, 1 to 179 degrees "
                                                   "(above 90 the cap overhangs its base)"),
    }


def perturb_properties() -> dict:
    """Options of a perturbation (Scene.droplet_tool and the droplet.perturb operator)."""
    return {
        "kind": EnumProperty(name="Kind", items=PERTURB_ITEMS, default="BUMP",
                             description="How the data points are moved before re-lofting"),
        "amplitude": FloatProperty(name="Amplitude", default=0.05, soft_min=-1.0, soft_max=1.0,
                                   subtype="DISTANCE", unit="LENGTH",
                                   description="Displacement along the surface normal (at most half the "
                                               "droplet's size)"),
        "width": FloatProperty(name="Width", default=0.3, soft_min=0.01, soft_max=10.0, subtype="DISTANCE",
                               unit="LENGTH", description="Standard deviation of the Gaussian bump (> 0)"),
        "count": IntProperty(name="Count", default=0, soft_min=limits.COUNT[0], soft_max=1000,
                             description="How many random points move (0: all movable points)"),
        "seed": IntProperty(name="Seed", default=0, soft_min=0, soft_max=2 ** 31 - 1,
                            description="Seed of the random perturbation (same seed, same shape), >= 0"),
    }


def solver_properties() -> dict:
    """Options of the solver (Object.droplet and the droplet.relax / droplet.step operators)."""
    return {
        "method": EnumProperty(name="Method", items=METHOD_ITEMS, default="DEFAULT",
                               description="Which solver relaxes the droplet: Equilibrium (constrained "
                                           "quasi-Newton) or the seed report's operator pair"),
        "contact_line": EnumProperty(name="Contact Line", items=CONTACT_LINE_ITEMS, default="PINNED",
                                     description="Whether the contact line is pinned or free to slide"),
        "young_angle": FloatProperty(name="Young Angle", default=math.radians(90.0), subtype="ANGLE",
                                     soft_min=math.radians(limits.YOUNG_ANGLE_DEG[0]),
                                     soft_max=math.radians(limits.YOUNG_ANGLE_DEG[1]),
                                     description="Equilibrium contact angle of the substrate, 1 to 179 "
                                                 "degrees (what a free contact line settles at)"),
        "gravity": FloatProperty(name="Gravity", default=0.0, soft_min=limits.GRAVITY[0],
                                 soft_max=limits.GRAVITY[1],
                                 description="G = rho g / gamma in 1/length^2 (surface tension gamma = 1), "
                                             "-100 to 100; 0 is weightless, large G flattens a puddle"),
        "tolerance": FloatProperty(name="Tolerance", default=1e-7, soft_min=limits.TOLERANCE[0],
                                   soft_max=limits.TOLERANCE[1], precision=9, step=0.001,
                                   description="Convergence tolerance on the relative constrained gradient "
                                               "(1e-14 to 0.1)"),
        "max_steps": IntProperty(name="Max Steps", default=500, soft_min=limits.MAX_STEPS[0],
                                 soft_max=limits.MAX_STEPS[1],
                                 description="Step limit of one relaxation (1 to 100000)"),
    }


def draw_create_options(layout, owner) -> None:
    """The create options of ``owner`` (Scene.droplet_tool or a droplet.create operator), those that
    apply to its size_by."""
    _split(layout)
    col = layout.column()
    for name in ("shape", "grid", "degree", "size_by"):
        col.prop(owner, name)
    if owner.size_by != "VOLUME_ANGLE":
        col.prop(owner, "base_radius")
    if owner.size_by in {"VOLUME", "VOLUME_ANGLE"}:
        col.prop(owner, "volume")
    if owner.size_by in {"ANGLE", "VOLUME_ANGLE"}:
        col.prop(owner, "contact_angle")


def draw_perturb_options(layout, owner, prefix: str = "") -> None:
    """The perturbation options of ``owner`` that apply to its kind (``prefix``: "perturb_" on
    Scene.droplet_tool, none on a droplet.perturb operator)."""
    _split(layout)
    kind = getattr(owner, prefix + "kind")
    layout.prop(owner, prefix + "kind")
    if kind != "MOVED":
        layout.prop(owner, prefix + "amplitude")
    if kind == "BUMP":
        layout.prop(owner, prefix + "width")
    elif kind == "RANDOM":
        layout.prop(owner, prefix + "count")
        layout.prop(owner, prefix + "seed")
    else:
        layout.label(text="Tab into the control grid, select" + (" and move" if kind == "MOVED" else "")
                     + " vertices", icon="INFO")


def _split(layout) -> None:
    layout.use_property_split = True
    layout.use_property_decorate = False


def add_properties(cls, *factories, prefix: str = "") -> type:
    """Give ``cls`` the properties the factories make (fresh ones per class)."""
    annotations = cls.__dict__.get("__annotations__", {})
    for factory in factories:
        for name, prop in factory().items():
            annotations[prefix + name] = prop
    cls.__annotations__ = annotations
    return cls


class DropletToolSettings(bpy.types.PropertyGroup):
    """Options of the next Create and Perturb (Scene.droplet_tool); perturbation fields are
    prefixed ``perturb_``."""


add_properties(DropletToolSettings, create_properties)
add_properties(DropletToolSettings, perturb_properties, prefix="perturb_")


class DropletSettings(bpy.types.PropertyGroup):
    """One droplet's state and settings (Object.droplet)."""
    role: EnumProperty(name="Role", items=ROLE_ITEMS, default="NONE", options={"HIDDEN"},
                       description="What this object is in a droplet")
    partner: PointerProperty(name="Partner", type=bpy.types.Object, options={"HIDDEN"},
                             description="The control grid of a surface, or the surface of a control grid")
    uid: StringProperty(name="Droplet ID", options={"HIDDEN"}, description="Identity of this droplet")
    token: StringProperty(name="Revision", options={"HIDDEN"},
                          description="Changes with every state write; caches compare it")
    state: StringProperty(name="State", options={"HIDDEN"},
                          description="The engine's droplet state (JSON): data points, degree, lofting, "
                                      "physics")
    start_state: StringProperty(name="Start", options={"HIDDEN"},
                                description="The unperturbed state at creation (JSON), for Reset")
    history: StringProperty(name="History", options={"HIDDEN"},
                            description="Per-step records of all relaxations since creation or reset (JSON)")
    tolerance_log10: FloatProperty(name="Tolerance (Power of Ten)", get=_get_tolerance_log10,
                                   set=_set_tolerance_log10, options={"HIDDEN"},
                                   soft_min=math.log10(limits.TOLERANCE[0]), soft_max=math.log10(limits.TOLERANCE[1]),
                                   precision=1, step=100,
                                   description="The tolerance as a power of ten (-7 is 1e-7), the way the panel "
                                               "shows it: a plain field cannot show so small a number")
    # display
    resolution: IntProperty(name="Resolution", default=0, soft_min=limits.RESOLUTION[0],
                            soft_max=limits.RESOLUTION[1], update=_reshow,
                            description="Mesh samples per grid interval, 0 to 16 (0: automatic, about 96 per "
                                        "direction and at least 2)")
    curvature_kind: EnumProperty(name="Curvature", items=KIND_ITEMS, default="MEAN", update=_recolor,
                                 description="Which curvature the colours show")
    range_mode: EnumProperty(name="Range", items=RANGE_ITEMS, default="AUTO", update=_recolor,
                             description="Colour range: automatic or fixed")
    range_low: FloatProperty(name="Low", default=0.9, update=_recolor,
                             description="Fixed range: value shown blue")
    range_high: FloatProperty(name="High", default=1.1, update=_recolor,
                              description="Fixed range: value shown red")
    legend_low: FloatProperty(name="Legend Low", options={"HIDDEN"}, precision=6,
                              description="Value shown in full blue")
    legend_center: FloatProperty(name="Legend Mean", options={"HIDDEN"}, precision=6,
                                 description="Value shown neutral (the mean)")
    legend_high: FloatProperty(name="Legend High", options={"HIDDEN"}, precision=6,
                               description="Value shown in full red")
    legend_kind: StringProperty(name="Legend Kind", options={"HIDDEN"})
    color_low: FloatVectorProperty(name="Low Colour", size=4, subtype="COLOR", min=0.0, max=1.0,
                                   options={"HIDDEN"})
    color_center: FloatVectorProperty(name="Mean Colour", size=4, subtype="COLOR", min=0.0, max=1.0,
                                      options={"HIDDEN"})
    color_high: FloatVectorProperty(name="High Colour", size=4, subtype="COLOR", min=0.0, max=1.0,
                                    options={"HIDDEN"})
    # latest statistics (written by the operators, shown in the Run panel)
    steps: IntProperty(name="Steps", options={"HIDDEN"}, description="Solver steps since creation or reset")
    energy: FloatProperty(name="Energy", options={"HIDDEN"}, precision=8)
    volume: FloatProperty(name="Volume", options={"HIDDEN"}, precision=8)
    target_volume: FloatProperty(name="Target Volume", options={"HIDDEN"}, precision=8)
    volume_rel_error: FloatProperty(name="Volume Error", options={"HIDDEN"})
    contact_angle: FloatProperty(name="Contact Angle", options={"HIDDEN"}, subtype="ANGLE",
                                 description="Mean contact angle of the current state (radians, as every "
                                             "angle in Blender; the interface shows degrees)")
    apex_height: FloatProperty(name="Apex Height", options={"HIDDEN"}, subtype="DISTANCE", unit="LENGTH",
                               description="Height of the highest point of the current state")
    version: IntProperty(name="Settings Version", options={"HIDDEN"}, default=0,
                         description="Layout of these settings (files from older add-on versions are "
                                     "converted on load)")
    converged: BoolProperty(name="Converged", options={"HIDDEN"})
    message: StringProperty(name="Message", options={"HIDDEN"})


add_properties(DropletSettings, solver_properties)


CLASSES = (DropletToolSettings, DropletSettings)


def register() -> None:
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Scene.droplet_tool = PointerProperty(type=DropletToolSettings)
    bpy.types.Object.droplet = PointerProperty(type=DropletSettings)


def unregister() -> None:
    del bpy.types.Object.droplet
    del bpy.types.Scene.droplet_tool
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
