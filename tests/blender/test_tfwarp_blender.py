"""The Blender add-on, headless: blender -b --factory-startup --python-use-system-env
--python-exit-code 1 --python tests/blender/test_tfwarp_blender.py (PYTHONPATH: the tfwarp
module; TFWARP_CLI: the tfwarp binary). A BVH is imported, each operator run on its action,
and the poses compared with Blender's import of the command's output for the same request."""
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import bpy

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "blender"))
import tfwarp_blender  # noqa: E402

CLI = os.environ["TFWARP_CLI"]
TMP = Path(tempfile.mkdtemp(prefix="tfwarp-blender-"))


def _open_without_universal_newlines():
    """Debian's Blender 3.4 BVH importer opens files with mode 'rU', which its Python 3.11 no
    longer accepts: the importer's module is given an open that drops the 'U'."""
    import builtins

    from io_anim_bvh import import_bvh as importer

    importer.open = lambda path, mode="r", *a, **k: builtins.open(path, mode.replace("U", ""), *a, **k)


def import_bvh(path, rotate_mode="NATIVE"):
    bpy.ops.object.select_all(action="DESELECT")
    bpy.ops.import_anim.bvh(filepath=str(path), rotate_mode=rotate_mode, update_scene_fps=True,
                            update_scene_duration=True)
    return bpy.context.active_object


def keyed_frames(action):
    counts = {len(c.keyframe_points) for c in action.fcurves}
    assert len(counts) == 1, f"curves with different key counts: {counts}"
    keys = [k.co[0] for k in action.fcurves[0].keyframe_points]
    assert all(k == round(k) for k in keys), "keys off whole frames"
    return counts.pop()


def skeleton_size(obj):
    heads = [b.head_local for b in obj.data.bones]
    return max(max(h[i] for h in heads) - min(h[i] for h in heads) for i in range(3))


def assert_same_poses(ours, theirs, frames):
    assert [b.name for b in ours.data.bones] == [b.name for b in theirs.data.bones]
    tolerance = 1e-4 * skeleton_size(theirs)
    worst = 0.0
    scene = bpy.context.scene
    start = int(theirs.animation_data.action.frame_range[0])
    for f in range(start, start + frames):
        scene.frame_set(f)
        for a, b in zip(ours.pose.bones, theirs.pose.bones):
            worst = max(worst, ((ours.matrix_world @ a.head) - (theirs.matrix_world @ b.head)).length)
    assert worst <= tolerance, f"poses differ by {worst} (tolerance {tolerance})"
    return worst


def check(bvh, operator, kwargs, cli_args, rotate_mode="NATIVE"):
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    ours = import_bvh(bvh, rotate_mode)
    bpy.context.view_layer.objects.active = ours
    assert operator(**kwargs) == {"FINISHED"}
    frames = keyed_frames(ours.animation_data.action)
    out = TMP / "cli.bvh"
    subprocess.run([CLI, *cli_args[:1], str(bvh), str(out), *cli_args[1:]], check=True, capture_output=True)
    theirs = import_bvh(out, rotate_mode)
    assert frames == keyed_frames(theirs.animation_data.action), "frame counts differ"
    worst = assert_same_poses(ours, theirs, frames)
    print(f"{bvh.name} {operator.idname()} {kwargs} {rotate_mode}: {frames} frames, worst {worst:.2e}")
    return ours, frames


def test_errors_are_reported():
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    bpy.ops.mesh.primitive_cube_add()
    try:
        bpy.ops.tfwarp.fit_action(frames=10)
    except RuntimeError as e:
        assert "not an armature" in str(e), e
    else:
        raise AssertionError("fit_action on a cube did not report an error")


def test_fit_to_sound(bvh, sound, beats):
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    ours = import_bvh(bvh)
    scene = bpy.context.scene
    scene.sequence_editor_create()
    for strip in list(scene.sequence_editor.sequences):
        scene.sequence_editor.sequences.remove(strip)
    strip = scene.sequence_editor.sequences.new_sound("sound", str(sound), 1, 1)
    assert bpy.ops.tfwarp.fit_to_sound(beats=beats) == {"FINISHED"}
    frames = keyed_frames(ours.animation_data.action)
    assert frames == strip.frame_final_duration
    if beats:  # the footfalls placed as the command places them
        out = TMP / "cli.bvh"
        subprocess.run([CLI, "sync", str(bvh), str(out), "--to", str(sound), "--beats"], check=True,
                       capture_output=True)
        theirs = import_bvh(out)
        worst = assert_same_poses(ours, theirs, frames)
        print(f"{bvh.name} fit_to_sound beats {sound.name}: {frames} frames, worst {worst:.2e}")


def main():
    bpy.ops.preferences.addon_enable(module="io_anim_bvh")
    _open_without_universal_newlines()
    tfwarp_blender.register()
    walk = ROOT / "media" / "walk.bvh"
    check(walk, bpy.ops.tfwarp.fit_action, {"frames": 75}, ["stretch", "--length", "75"])
    check(walk, bpy.ops.tfwarp.fit_action, {"factor": 0.7}, ["stretch", "--factor", "0.7"], "QUATERNION")
    check(walk, bpy.ops.tfwarp.loop_action, {"cycles": 2}, ["loop", "--cycles", "2"])
    shared = ROOT.parent / "shared" / "media" / "motion" / "bandai1_walk_normal_001.bvh"
    if shared.exists():
        check(shared, bpy.ops.tfwarp.fit_action, {"frames": 150}, ["stretch", "--length", "150"], "XYZ")
    elif os.environ.get("CI"):
        raise AssertionError(f"shared test data missing in CI: {shared}")
    else:
        print(f"skipped: shared test data not found at {shared}")
    test_fit_to_sound(walk, ROOT / "media" / "voice.wav", False)
    test_fit_to_sound(walk, ROOT / "media" / "clicks.wav", True)
    assert bpy.ops.tfwarp.detect_cycle() == {"FINISHED"}
    assert "frames" in bpy.context.window_manager.tfwarp_cycle
    test_errors_are_reported()
    tfwarp_blender.unregister()
    print("tfwarp_blender: all checks passed")


try:
    main()
finally:
    shutil.rmtree(TMP, ignore_errors=True)
