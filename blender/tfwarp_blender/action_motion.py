"""An armature's Action as a tfwarp.Motion and back.

The engine's motion is BVH's: Y up, each joint's rotation relative to its parent in the rest
pose's world-aligned axes, its offset the rest head relative to the parent's. A pose bone's
rotation is relative to its own rest orientation R in armature space, so the joint's rotation
is R P R^-1 and its position channels R loc + offset (then turned from Blender's Z up to Y up,
the inverse of what Blender's BVH importer does). Going back inverts both, into each bone's own
rotation mode, keeping quaternion signs and Euler angles continuous from frame to frame.
"""
import math

import numpy as np
from mathutils import Euler, Matrix, Quaternion, Vector

# Blender (x, y, z) -> BVH (x, z, -y).
TO_BVH = Matrix(((1, 0, 0), (0, 0, 1), (0, -1, 0)))
FROM_BVH = TO_BVH.transposed()
ROTATION = ["Zrotation", "Xrotation", "Yrotation"]  # R = Rz Rx Ry, Blender's Euler order 'YXZ'
POSITION = ["Xposition", "Yposition", "Zposition"]


def bones_in_order(armature):
    """The armature's bones, every parent before its children."""
    out = []

    def visit(bone):
        out.append(bone)
        for child in bone.children:
            visit(child)

    for bone in armature.data.bones:
        if bone.parent is None:
            visit(bone)
    return out


def action_frames(action):
    start, end = action.frame_range
    return int(round(start)), int(round(end))


def _curves(action, bone, prop, count):
    path = f'pose.bones["{bone.name}"].{prop}'
    found = [action.fcurves.find(path, index=i) for i in range(count)]
    return found if any(found) else None


def _sample(curves, defaults, frames):
    return [[c.evaluate(f) if c else d for f in frames] for c, d in zip(curves, defaults)]


def _pose_rotation(pose_bone, action, frames):
    """Per frame, the bone's pose rotation as a 3x3 matrix."""
    mode = pose_bone.rotation_mode
    bone = pose_bone.bone
    if mode == "QUATERNION":
        curves = _curves(action, bone, "rotation_quaternion", 4)
        values = _sample(curves or [None] * 4, pose_bone.rotation_quaternion, frames)
        return [Quaternion(q).normalized().to_matrix() for q in zip(*values)]
    if mode == "AXIS_ANGLE":
        curves = _curves(action, bone, "rotation_axis_angle", 4)
        values = _sample(curves or [None] * 4, pose_bone.rotation_axis_angle, frames)
        return [Matrix.Rotation(a, 3, Vector((x, y, z)).normalized()) for a, x, y, z in zip(*values)]
    curves = _curves(action, bone, "rotation_euler", 3)
    values = _sample(curves or [None] * 3, pose_bone.rotation_euler, frames)
    return [Euler(e, mode).to_matrix() for e in zip(*values)]


def _rest(bone):
    """The bone's rest orientation and head in armature space."""
    return bone.matrix_local.to_3x3().normalized(), bone.head_local.copy()


def action_to_motion(tfwarp, armature, action, rate):
    """The action over its whole frames as a Motion, and what motion_to_action needs back."""
    start, end = action_frames(action)
    frames = list(range(start, end + 1))
    joints, columns, layout = [], [], []
    bones = bones_in_order(armature)
    index = {b.name: i for i, b in enumerate(bones)}
    for bone in bones:
        pose_bone = armature.pose.bones[bone.name]
        rest, head = _rest(bone)
        parent_head = _rest(bone.parent)[1] if bone.parent else Vector((0, 0, 0))
        offset = TO_BVH @ (head - parent_head)
        loc_curves = _curves(action, bone, "location", 3)
        moves = bone.parent is None or loc_curves is not None
        channels = (POSITION if moves else []) + ROTATION
        joints.append({"name": bone.name, "parent": index[bone.parent.name] if bone.parent else -1,
                       "offset": tuple(offset), "channels": channels, "has_end_site": not bone.children,
                       "end_offset": tuple(TO_BVH @ (bone.tail_local - head))})
        if moves:
            locs = _sample(loc_curves or [None] * 3, pose_bone.location, frames)
            pos = [TO_BVH @ (rest @ Vector(v)) + offset for v in zip(*locs)]
            columns += [[p[k] for p in pos] for k in range(3)]
        to_bvh = TO_BVH @ rest
        previous = Euler((0, 0, 0), "YXZ")
        angles = []
        for r in _pose_rotation(pose_bone, action, frames):
            previous = (to_bvh @ r @ to_bvh.transposed()).to_euler("YXZ", previous)
            angles.append(previous)
        columns += [[math.degrees(e.z) for e in angles], [math.degrees(e.x) for e in angles],
                    [math.degrees(e.y) for e in angles]]
        layout.append((bone.name, moves))
    channels = np.array(columns, dtype=np.float32).T.copy()
    return tfwarp.Motion.from_joints(joints, rate, channels), layout


def _replace_curves(action, bone_name, prop, values, start):
    """Keys on whole frames start, start + 1, ... for each component of `values` (frames x n)."""
    path = f'pose.bones["{bone_name}"].{prop}'
    for c in [c for c in action.fcurves if c.data_path == path]:
        action.fcurves.remove(c)
    frames = np.arange(start, start + len(values), dtype=np.float32)
    for i in range(values.shape[1]):
        curve = action.fcurves.new(path, index=i, action_group=bone_name)
        curve.keyframe_points.add(len(values))
        co = np.empty(2 * len(values), dtype=np.float32)
        co[0::2], co[1::2] = frames, values[:, i]
        curve.keyframe_points.foreach_set("co", co)
        curve.keyframe_points.foreach_set("interpolation", [1] * len(values))  # LINEAR
        curve.update()


def _pose_values(pose_bone, rotations):
    """The rotations (3x3 pose matrices) in the bone's own mode, continuous over frames."""
    mode = pose_bone.rotation_mode
    out = []
    if mode == "QUATERNION":
        previous = None
        for r in rotations:
            q = r.to_quaternion()
            if previous is not None and q.dot(previous) < 0:
                q.negate()
            out.append(tuple(q))
            previous = q
        return "rotation_quaternion", np.array(out)
    if mode == "AXIS_ANGLE":
        for r in rotations:
            axis, angle = r.to_quaternion().to_axis_angle()
            out.append((angle, *axis))
        return "rotation_axis_angle", np.array(out)
    previous = Euler((0, 0, 0), mode)
    for r in rotations:
        previous = r.to_euler(mode, previous)
        out.append(tuple(previous))
    return "rotation_euler", np.array(out)


def motion_to_action(motion, armature, action, layout, start):
    """The motion's frames written into the action's bone curves from frame `start` on."""
    data = motion.channels
    column = 0
    for bone_name, moves in layout:
        bone = armature.data.bones[bone_name]
        pose_bone = armature.pose.bones[bone_name]
        rest, head = _rest(bone)
        parent_head = _rest(bone.parent)[1] if bone.parent else Vector((0, 0, 0))
        offset = TO_BVH @ (head - parent_head)
        if moves:
            pos = data[:, column : column + 3]
            column += 3
            back = rest.transposed() @ FROM_BVH
            locs = np.array([tuple(back @ (Vector(p) - offset)) for p in pos])
            _replace_curves(action, bone_name, "location", locs, start)
        to_bvh = TO_BVH @ rest
        z, x, y = (np.radians(data[:, column + k].astype(np.float64)) for k in range(3))
        column += 3
        rotations = [to_bvh.transposed() @ Euler((a, b, c), "YXZ").to_matrix() @ to_bvh for a, b, c in zip(x, y, z)]
        prop, values = _pose_values(pose_bone, rotations)
        _replace_curves(action, bone_name, prop, values, start)
