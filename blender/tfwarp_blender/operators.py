"""The add-on's operators: each reads the active armature's Action as a motion, runs one tfwarp
call on it and writes the result back as keys on whole frames (undoable)."""
import bpy

from . import action_motion
from . import engine
from .engine import tfwarp


def _armature_action(context):
    obj = context.active_object
    if obj is None or obj.type != "ARMATURE":
        raise ValueError("the active object is not an armature")
    if obj.animation_data is None or obj.animation_data.action is None:
        raise ValueError(f"{obj.name} has no action")
    return obj, obj.animation_data.action


def _rate(scene):
    return scene.render.fps / scene.render.fps_base


def _retime(operator, context, run):
    """Action -> motion -> run(motion) -> action, with errors reported, not raised."""
    try:
        obj, action = _armature_action(context)
        motion, layout = action_motion.action_to_motion(tfwarp, obj, action, _rate(context.scene))
        out = run(motion)
        start, _ = action_motion.action_frames(action)
        action_motion.motion_to_action(out, obj, action, layout, start)
    except (ValueError, OSError) as e:
        operator.report({"ERROR"}, str(e))
        return {"CANCELLED"}
    operator.report({"INFO"}, f"{action.name}: {motion.frames} -> {out.frames} frames")
    return {"FINISHED"}


class TFWARP_OT_fit_action(bpy.types.Operator):
    """Fit the action to exactly N frames by repeating or dropping whole cycles"""

    bl_idname = "tfwarp.fit_action"
    bl_label = "Fit Action"
    bl_options = {"REGISTER", "UNDO"}

    frames: bpy.props.IntProperty(name="Frames", default=0, min=0, description="output frames (0: use factor)")
    factor: bpy.props.FloatProperty(name="Factor", default=1.0, min=0.0, description="output / input duration")
    root: bpy.props.EnumProperty(name="Root", items=[("travel", "Travel", ""), ("inplace", "In place", "")])

    def execute(self, context):
        target = {"length": self.frames} if self.frames > 0 else {"factor": self.factor}
        return _retime(self, context, lambda m: tfwarp.stretch_motion(m, root=self.root, **target))


class TFWARP_OT_loop_action(bpy.types.Operator):
    """Make the action a seamless loop of K whole cycles"""

    bl_idname = "tfwarp.loop_action"
    bl_label = "Loop Action"
    bl_options = {"REGISTER", "UNDO"}

    cycles: bpy.props.IntProperty(name="Cycles", default=1, min=1)
    root: bpy.props.EnumProperty(name="Root", items=[("travel", "Travel", ""), ("inplace", "In place", "")])

    def execute(self, context):
        return _retime(self, context, lambda m: tfwarp.loop_motion(m, cycles=self.cycles, root=self.root))


def _sound_strip(scene, strip_name):
    strips = scene.sequence_editor.sequences_all if scene.sequence_editor else []
    sounds = [s for s in strips if s.type == "SOUND" and (not strip_name or s.name == strip_name)]
    if not sounds:
        raise ValueError(f"no sound strip {strip_name!r}" if strip_name else "the scene has no sound strip")
    return sounds[0]


class TFWARP_OT_fit_to_sound(bpy.types.Operator):
    """Fit the action to the duration of a sound strip (with Beats, its footfalls on the beats)"""

    bl_idname = "tfwarp.fit_to_sound"
    bl_label = "Fit to Sound"
    bl_options = {"REGISTER", "UNDO"}

    strip: bpy.props.StringProperty(name="Sound strip", default="", description="empty: the first sound strip")
    beats: bpy.props.BoolProperty(
        name="Beats", default=False,
        description="footfalls on the beats of the whole sound file, fitted to its duration (tfwarp sync --beats)")

    def execute(self, context):
        try:
            strip = _sound_strip(context.scene, self.strip)
        except ValueError as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        if self.beats:
            path = bpy.path.abspath(strip.sound.filepath)
            return _retime(self, context, lambda m: engine.sync_to_beats(m, path))
        frames = strip.frame_final_duration
        return _retime(self, context, lambda m: tfwarp.stretch_motion(m, length=frames))


class TFWARP_OT_detect_cycle(bpy.types.Operator):
    """Detect the gait cycle of the active action"""

    bl_idname = "tfwarp.detect_cycle"
    bl_label = "Detect Cycle"

    def execute(self, context):
        try:
            obj, action = _armature_action(context)
            motion, _ = action_motion.action_to_motion(tfwarp, obj, action, _rate(context.scene))
            c = tfwarp.motion_cycle(motion)
        except (ValueError, OSError) as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        text = (f"{c['cycle_frames']:.1f} frames ({c['driving_group']})" if c["found"] else "no clear cycle")
        context.window_manager.tfwarp_cycle = text
        self.report({"INFO"}, text)
        return {"FINISHED"}


classes = (TFWARP_OT_fit_action, TFWARP_OT_loop_action, TFWARP_OT_fit_to_sound, TFWARP_OT_detect_cycle)
