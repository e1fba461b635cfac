"""Makes docs/images/panel.png: the Droplet tab beside a relaxed droplet, in a real Blender window.

    xvfb-run -a -s "-screen 0 1500x1400x24" blender --python docs/images/make_panel_screenshot.py -- OUT.png

with the add-on installed and enabled in the profile, e.g. into a fresh one (Debian's Blender 3.4
takes the legacy zip)::

    BLENDER_USER_RESOURCES=DIR blender -b --factory-startup \
        --python-expr "import bpy; bpy.context.preferences.view.show_splash = False" \
        -P addon_build/install.py -- dist/droplet-legacy-VERSION.zip

The tab is brought up as a user would: Ctrl+wheel over the sidebar (xdotool). Crop and shrink the
result before committing it:  convert OUT.png -crop 1000x1190+240+50 -resize 62% panel.png
(or with Pillow: ``Image.open(OUT).crop((240, 50, 1240, 1240)).resize((620, 738))``).
"""
import subprocess
import sys

import bpy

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
        bpy.ops.droplet.create(grid=32)
        bpy.ops.droplet.perturb(kind="BUMP", amplitude=0.08, width=0.35)
        bpy.ops.droplet.relax(gravity=3.0)
        bpy.data.objects["Droplet Grid"].hide_set(True)
        bpy.ops.view3d.view_selected()
        for _ in range(3):
            bpy.ops.view3d.zoom(delta=-1)
    space = area.spaces.active
    space.show_region_ui = True
    space.overlay.show_floor = True
    bpy.types.DROPLET_PT_create.append(mark)
    bpy.app.timers.register(find_tab, first_interval=0.5)


def find_tab():
    window, area, region, sidebar = context()
    if drawn["n"] or drawn["wheel"] >= 12:
        bpy.app.timers.register(shoot, first_interval=0.5)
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
    print("SCREENSHOT", OUT, "area", area.x, area.y, area.width, area.height)
    bpy.ops.wm.quit_blender()


bpy.app.timers.register(setup, first_interval=2.0)
