"""A droplet's quasi-static protocol (Object.droplet_protocol): the volumes to step through, how the
states go on the timeline, and the recorded state table (JSON, saved with the .blend)."""
from __future__ import annotations

import bpy
from bpy.props import FloatProperty, IntProperty, PointerProperty, StringProperty


def protocol_properties() -> dict:
    """Options of a protocol (Object.droplet_protocol and the droplet.protocol operator)."""
    return {
        "volumes": StringProperty(name="Volumes", default="",
                                  description="Comma-separated volumes V0,V1,... to step through (empty: "
                                              "Count volumes from Start to End)"),
        "volume_start": FloatProperty(name="Start", default=1.0, soft_min=1e-6, soft_max=1e6, unit="VOLUME",
                                      description="First volume (the start state is relaxed at it)"),
        "volume_end": FloatProperty(name="End", default=3.0, soft_min=1e-6, soft_max=1e6, unit="VOLUME",
                                    description="Last volume"),
        "count": IntProperty(name="Count", default=9, soft_min=1, soft_max=1000,
                             description="Number of volumes from Start to End, evenly spaced (1 to 1000)"),
        "frames_per_state": IntProperty(name="Frames per State", default=10, soft_min=1, soft_max=1000,
                                        description="Timeline frames between two baked states"),
    }


class ProtocolSettings(bpy.types.PropertyGroup):
    """A droplet's protocol settings and its last recorded protocol (Object.droplet_protocol)."""
    table: StringProperty(name="States", options={"HIDDEN"},
                          description="The recorded states of the last protocol (JSON list of relax's dicts)")
    jumps: StringProperty(name="Jumps", options={"HIDDEN"},
                          description="The jumps the last protocol detected (JSON list)")
    message: StringProperty(name="Message", options={"HIDDEN"})


ProtocolSettings.__annotations__.update(protocol_properties())
SETTINGS = tuple(protocol_properties())
CLASSES = (ProtocolSettings,)


def register() -> None:
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Object.droplet_protocol = PointerProperty(type=ProtocolSettings)


def unregister() -> None:
    del bpy.types.Object.droplet_protocol
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
