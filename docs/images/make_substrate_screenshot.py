"""Makes docs/images/substrate.png: a drop relaxed on a wettable disk (60 degrees) in a repellent
plane (120 degrees): the 60 degree cap of its volume, the Substrate object showing the map, and the Droplet tab with the Physics
panel's substrate picker and the Substrate panel's legend, in a real Blender window.

    xvfb-run -a -s "-screen 0 1500x1400x24" blender --python docs/images/make_substrate_screenshot.py -- OUT.png

with the add-on installed and enabled in the profile (see tests/gui/test_gui_window.py for how).
Crop and shrink the result before committing it:  convert OUT.png -crop 1220x1290+0+40 -resize 65% substrate.png
"""
import math
import subprocess
import sys

import bpy
from mathutils import Quaternion

OUT = sys.argv[sys.argv.index("--") + 1]
drawn = {"n": 0, "wheel": 0}


def context():
    window = bpy.context.window_manager.windows[0]
    area = max((a for a in window.screen.areas if a.type == "VIEW_3D"), key=lambda a: a.width * a.height)
    region = next(r for r in area.regions if r.type == "WINDOW")
    sidebar = next(r for r in area.regions if r.type == "UI")
    return window, area, region, sidebar


def mark(self, context):
    drawn["n"] += 1


def setup():
    window, area, region, _ = context()
    with bpy.context.temp_override(window=window, screen=window.screen, area=area, region=region):
        bpy.ops.object.select_all(action="SELECT")
        bpy.ops.object.delete()
        bpy.ops.droplet.create(grid=32, base_radius=0.8, size_by="VOLUME", volume=1.2)
        bpy.ops.droplet.substrate_add(preset="DISK", center=(0.0, 0.0), radius=1.6, patch_angle=math.radians(60),
                                      background_angle=math.radians(120), size=2.4, resolution=256)
        bpy.ops.droplet.relax(contact_line="FREE", young_angle=math.radians(60), max_steps=3000)
        bpy.data.objects["Droplet Grid"].hide_set(True)
    space = area.spaces.active
    space.show_region_ui = True
    space.shading.type = "SOLID"
    space.shading.color_type = "VERTEX"
    space.overlay.show_floor = False
    r3d = space.region_3d
    r3d.view_rotation = Quaternion((1, 0, 0), math.radians(55)) @ Quaternion((0, 0, 1), math.radians(0))
    r3d.view_rotation = Quaternion((0, 0, 1), math.radians(25)) @ r3d.view_rotation
    r3d.view_location = (0.0, 0.0, 0.2)
    r3d.view_distance = 6.5
    bpy.types.DROPLET_PT_create.append(mark)
    bpy.app.timers.register(find_tab, first_interval=0.5)


def find_tab():
    window, area, region, sidebar = context()
    if drawn["n"] or drawn["wheel"] >= 12:
        bpy.app.timers.register(shoot, first_interval=0.8)
        return None
    x = window.x + sidebar.x + sidebar.width - 8  # over the tab strip: no field there to scroll by mistake
    y = window.height - (sidebar.y + int(sidebar.height * 0.9))
    subprocess.run(["xdotool", "mousemove", str(x), str(y)], check=True)
    subprocess.run(["xdotool", "keydown", "ctrl", "click", "5", "keyup", "ctrl"], check=True)
    drawn["wheel"] += 1
    area.tag_redraw()
    return 0.4


def shoot():
    window, area, region, _ = context()
    subprocess.run(["xdotool", "mousemove", "5", "5"], check=True)  # no hover highlights
    with bpy.context.temp_override(window=window, screen=window.screen, area=area, region=region):
        bpy.ops.screen.screenshot(filepath=OUT)
    print("SCREENSHOT", OUT)
    bpy.ops.wm.quit_blender()


bpy.app.timers.register(setup, first_interval=2.0)
