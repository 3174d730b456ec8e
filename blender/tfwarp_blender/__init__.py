"""tfwarp for Blender: fit, loop and retime an armature's Action by whole cycles."""
bl_info = {
    "name": "tfwarp",
    "description": "Fit, loop and retime armature actions by whole cycles (tfwarp engine)",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "Dope Sheet / NLA > Sidebar > tfwarp",
    "category": "Animation",
}

import bpy  # noqa: E402

from . import operators, panel  # noqa: E402

_classes = operators.classes + panel.classes


def register():
    bpy.types.WindowManager.tfwarp_cycle = bpy.props.StringProperty(default="")
    for cls in _classes:
        bpy.utils.register_class(cls)


def unregister():
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)
    del bpy.types.WindowManager.tfwarp_cycle
