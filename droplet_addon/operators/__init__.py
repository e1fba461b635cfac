"""The droplet operators (their bl_idname values are a contract: droplet.create, droplet.perturb,
droplet.relax, droplet.step, droplet.reset, droplet.bake, droplet.bake_clear, droplet.export_history,
droplet.export_nurbs)."""
from .create import DROPLET_OT_create
from .export import DROPLET_OT_export_history, DROPLET_OT_export_nurbs
from .perturb import DROPLET_OT_perturb
from .relax import DROPLET_OT_relax, DROPLET_OT_step
from .reset import DROPLET_OT_reset
from .shape_keys import DROPLET_OT_bake, DROPLET_OT_bake_clear

CLASSES = (DROPLET_OT_create, DROPLET_OT_perturb, DROPLET_OT_relax, DROPLET_OT_step, DROPLET_OT_reset,
           DROPLET_OT_bake, DROPLET_OT_bake_clear, DROPLET_OT_export_history, DROPLET_OT_export_nurbs)
