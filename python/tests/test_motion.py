"""tfwarp's motion: read, stretch, loop and write give the tfwarp command's files byte for byte."""
import json

import numpy as np
import pytest

import tfwarp

from conftest import MEDIA

WALK = MEDIA / "walk.bvh"


def test_a_motion_keeps_its_hierarchy_and_channels(tmp_path):
    m = tfwarp.read_bvh(WALK)
    assert m.is_bvh and m.rate > 0 and m.frames > 10
    joints = m.joints
    assert joints[0]["parent"] == -1 and all(j["parent"] < i for i, j in enumerate(joints))
    assert m.channels.shape == (m.frames, sum(len(j["channels"]) for j in joints))
    assert len(m.channel_names) == m.channels.shape[1]
    tfwarp.write_bvh(m, tmp_path / "same.bvh")
    again = tfwarp.read_bvh(tmp_path / "same.bvh")
    assert again.joints == joints and np.array_equal(again.channels, m.channels)


@pytest.mark.parametrize(
    "kwargs, options",
    [
        ({"factor": 1.6}, ["--factor", "1.6"]),
        ({"length": 50, "root": "inplace", "feet": "free"}, ["--length", "50", "--root", "inplace", "--feet", "free"]),
        ({"duration": 3.0, "method": "resample"}, ["--duration", "3", "--method", "resample"]),
    ],
)
def test_stretch_motion_writes_the_commands_file(cli, tmp_path, kwargs, options):
    out = tfwarp.stretch_motion(tfwarp.read_bvh(WALK), **kwargs)
    tfwarp.write_bvh(out, tmp_path / "py.bvh")
    cli("stretch", WALK, tmp_path / "cli.bvh", *options)
    assert (tmp_path / "py.bvh").read_bytes() == (tmp_path / "cli.bvh").read_bytes()


def test_loop_motion_writes_the_commands_file(cli, tmp_path):
    out = tfwarp.loop_motion(tfwarp.read_bvh(WALK), cycles=3)
    tfwarp.write_bvh(out, tmp_path / "py.bvh")
    cli("loop", WALK, tmp_path / "cli.bvh", "--cycles", "3")
    assert (tmp_path / "py.bvh").read_bytes() == (tmp_path / "cli.bvh").read_bytes()


def test_motion_cycle_is_the_commands(cli):
    ours = tfwarp.motion_cycle(tfwarp.read_bvh(WALK))
    theirs = json.loads(cli("cycle", WALK, "--json").stdout)
    assert ours["found"] == theirs["found"]
    assert ours["cycle_frames"] == pytest.approx(theirs["cycle_frames"], abs=1e-9)
    assert ours["driving_group"] == theirs["driving_group"]
    assert [g["name"] for g in ours["groups"]] == [g["name"] for g in theirs["groups"]]


def test_a_motion_built_from_joints_stretches_as_the_file_does():
    m = tfwarp.read_bvh(WALK)
    rebuilt = tfwarp.Motion.from_joints(m.joints, m.rate, m.channels)
    a = tfwarp.stretch_motion(m, factor=1.4).channels
    b = tfwarp.stretch_motion(rebuilt, factor=1.4).channels
    assert np.array_equal(a, b)


def test_channels_can_be_replaced():
    m = tfwarp.read_bvh(WALK)
    c = m.channels
    m.channels = c[: len(c) // 2]
    assert m.frames == len(c) // 2
    with pytest.raises(ValueError, match="channels"):
        m.channels = c[:, :3]


def test_bad_motion_input_raises(tmp_path):
    with pytest.raises(OSError, match="no-such.bvh"):
        tfwarp.read_bvh(tmp_path / "no-such.bvh")
    (tmp_path / "bad.bvh").write_text("HIERARCHY\nROOT Hips\n{\n")
    with pytest.raises(OSError, match="bad.bvh:"):
        tfwarp.read_bvh(tmp_path / "bad.bvh")
    m = tfwarp.read_bvh(WALK)
    with pytest.raises(ValueError, match="--root sideways: expected travel or inplace"):
        tfwarp.stretch_motion(m, factor=2.0, root="sideways")
    # Motion has no ratio bound, only one on the output's size.
    assert tfwarp.stretch_motion(m, factor=0.02).frames == max(1, round(0.02 * m.frames))
    with pytest.raises(ValueError, match="a motion may have"):
        tfwarp.stretch_motion(m, factor=1e9)


def test_real_captures_match_the_command(cli, tmp_path, shared_motion):
    for path in sorted(shared_motion.glob("*.bvh"))[:3]:
        out = tfwarp.stretch_motion(tfwarp.read_bvh(path), factor=1.3)
        tfwarp.write_bvh(out, tmp_path / "py.bvh")
        cli("stretch", path, tmp_path / "cli.bvh", "--factor", "1.3")
        assert (tmp_path / "py.bvh").read_bytes() == (tmp_path / "cli.bvh").read_bytes(), path.name
