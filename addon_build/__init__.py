"""Build tooling for the Blender extension and the legacy add-on zip (run by `make extension`).

Not part of the extension itself (and not named "packaging", which would shadow the PyPI module
matplotlib and pip import): it stages droplet_addon/ and engine/ with the manifest and the
scipy wheels, then calls the blender_ext.py that ships inside bpy to build and validate.
"""
