"""The tfwarp sidebar tab in the Dope Sheet and the NLA editor."""
import bpy


def draw(layout, context):
    col = layout.column(align=True)
    col.operator("tfwarp.fit_action")
    col.operator("tfwarp.loop_action")
    col.operator("tfwarp.fit_to_sound")
    row = layout.row()
    row.operator("tfwarp.detect_cycle", text="", icon="FILE_REFRESH")
    row.label(text="Cycle: " + (context.window_manager.tfwarp_cycle or "not detected"))


class TFWARP_PT_dopesheet(bpy.types.Panel):
    bl_label = "tfwarp"
    bl_space_type = "DOPESHEET_EDITOR"
    bl_region_type = "UI"
    bl_category = "tfwarp"

    def draw(self, context):
        draw(self.layout, context)


class TFWARP_PT_nla(bpy.types.Panel):
    bl_label = "tfwarp"
    bl_space_type = "NLA_EDITOR"
    bl_region_type = "UI"
    bl_category = "tfwarp"

    def draw(self, context):
        draw(self.layout, context)


classes = (TFWARP_PT_dopesheet, TFWARP_PT_nla)
