"""A material that renders the ``curvature`` colour attribute (Cycles and EEVEE; Workbench reads the
attribute directly when its colour type is Attribute)."""
from __future__ import annotations

import bpy

from .mesh_io import COLOR_ATTRIBUTE

MATERIAL_NAME = "Droplet Curvature"


def curvature_material() -> bpy.types.Material:
    """The shared material (made once per file): Attribute "curvature" -> Principled BSDF base colour."""
    mat = bpy.data.materials.get(MATERIAL_NAME)
    if mat is not None:
        return mat
    mat = bpy.data.materials.new(MATERIAL_NAME)
    if mat.node_tree is None:  # Blender < 5 makes node trees on request; 5.x always has one
        mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    bsdf = next((n for n in nodes if n.type == "BSDF_PRINCIPLED"),
                None) or nodes.new("ShaderNodeBsdfPrincipled")
    attr = nodes.new("ShaderNodeAttribute")
    attr.attribute_name = COLOR_ATTRIBUTE
    attr.location = (bsdf.location[0] - 300, bsdf.location[1])
    links.new(attr.outputs["Color"], bsdf.inputs["Base Color"])
    if "Roughness" in bsdf.inputs:
        bsdf.inputs["Roughness"].default_value = 0.35
    return mat
