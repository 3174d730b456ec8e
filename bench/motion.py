#!/usr/bin/python3
"""Motion benchmark: every walk in ../shared/media/motion (and media/walk.bvh) stretched x2 and
x3.5 and looped, by tfwarp (LCT, whole cycles), tfwarp --method resample (plain time
resampling, the paper's reparametrisation) and crossfade concatenation (the way animation tools
extend and loop a clip: copies joined with a linear blend). Writes the section between
<!-- motion:begin --> and <!-- motion:end --> in bench/RESULTS.md.

Metrics (rotations as quaternions, so Euler wraps never count as motion):
  over p99 %   share of output frames whose pose step (RMS over joints of the frame-to-frame
               rotation angle) or angular-velocity jump exceeds the input's own 99th percentile
               (the input itself: ~1-2 %); for loops the wrap (last -> first frame) is included.
  max/p99      largest such value over the output / the input's 99th percentile (velocity jump).
  wraps        output frames where some Euler channel jumps by more than 90 degrees.
  NPSS         normalised power spectrum similarity distance (Gopalakrishnan et al. 2019) of the
               joint rotation vectors, input vs output, Welch spectra, power-weighted; 0 = same.
  travel/cycle median ground displacement over one cycle, output / input.
  foot slide   mean horizontal foot speed (cm or file units per frame) while the foot is in
               contact (lowest 15 % of its height range), output / input. The input is measured
               over its steady frames (root travelling at >= half its median speed per cycle), so
               a standing start (media/walk.bvh) does not lower the reference. In-place output is
               compared with the input made in place by the same rule (made_in_place: the
               travel joint's speed in its own heading's frame, averaged over a cycle, taken
               out, the heading kept), so the slide that removing the travel causes (the
               treadmill's own) is not counted against the warp. A loop is compared with the input frames it
               repeats (its section of the input), since sections of a capture slide
               differently.

Edge cases (section motion_edges, its own functions below): the walks and three cases the bench
makes from them (120 fps and trimmed to 2.2 cycles; played 1.5x, a run's short cycle; turned 180
degrees between straight parts, at 120 fps), x0.5 / x1.5 / x2 / x3.5 and 2-cycle loops: angular
speed and acceleration peaks against the input's, what the foot lock's IK adds to them, travel
speed and foot slide. --before TFWARP adds a table from another build; --only edges skips the rest.

Usage: /usr/bin/python3 bench/motion.py --tfwarp build/tfwarp [--before main/build/tfwarp] [--only edges]
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

import numpy as np
from scipy.signal import welch
from scipy.spatial.transform import Rotation

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SHARED = os.path.join(ROOT, "..", "shared", "media", "motion")
WALKS = ["bandai1_walk_normal_001.bvh", "bandai1_walk_active_001.bvh", "bandai2_walk_normal_001.bvh",
         "bvhpython_test_freebvh.bvh", "games105_walk_forward.bvh"]


def parse_bvh(path):
    toks = open(path, "rb").read().decode("utf-8", "replace").split()
    joints, stack, i = [], [], 0
    while toks[i] != "MOTION":
        t = toks[i]
        if t in ("ROOT", "JOINT"):
            name = toks[i + 1]
            joints.append({"name": name, "parent": stack[-1] if stack else -1, "channels": [], "offset": None})
            i += 2
            continue
        if t == "End":
            depth = 0
            while True:
                i += 1
                if toks[i] == "{":
                    depth += 1
                elif toks[i] == "}":
                    depth -= 1
                    if depth == 0:
                        break
            i += 1
            continue
        if t == "{":
            stack.append(len(joints) - 1)
        elif t == "}":
            stack.pop()
        elif t == "OFFSET":
            joints[-1]["offset"] = np.array([float(x) for x in toks[i + 1:i + 4]])
            i += 4
            continue
        elif t == "CHANNELS":
            n = int(toks[i + 1])
            joints[-1]["channels"] = toks[i + 2:i + 2 + n]
            i += 2 + n
            continue
        i += 1
    frames = int(toks[i + 2])
    ft = float(toks[i + 5])
    nch = sum(len(j["channels"]) for j in joints)
    vals = np.array([float(x) for x in toks[i + 6:]])
    rows = len(vals) // nch
    vals = vals[:rows * nch].reshape(rows, nch)
    col = 0
    for j in joints:
        j["cols"] = list(range(col, col + len(j["channels"])))
        col += len(j["channels"])
    return {"joints": joints, "frame_time": ft, "values": vals}


def rotations(b):
    """Per joint with 3 rotation channels: scipy Rotation over frames."""
    out = []
    for j in b["joints"]:
        rc = [(c, ch[0]) for c, ch in zip(j["cols"], j["channels"]) if ch.endswith("rotation")]
        if len(rc) != 3:
            out.append(None)
            continue
        order = "".join(a for _, a in rc)
        out.append(Rotation.from_euler(order, b["values"][:, [c for c, _ in rc]], degrees=True))
    return out


def frame_stats(rots, cyclic=False):
    ws = []
    for r in rots:
        if r is None:
            continue
        nxt = r[np.r_[1:len(r), 0]] if cyclic else r[1:]
        cur = r if cyclic else r[:-1]
        ws.append((cur.inv() * nxt).as_rotvec())
    w = np.stack(ws)  # joints x steps x 3
    step = np.sqrt((np.linalg.norm(w, axis=2) ** 2).mean(axis=0))
    dw = np.roll(w, -1, axis=1) - w if cyclic else w[:, 1:] - w[:, :-1]
    jump = np.sqrt((np.linalg.norm(dw, axis=2) ** 2).mean(axis=0))
    return step, jump


def rotvec_curves(rots):
    curves = []
    for r in rots:
        if r is None:
            continue
        mean = r.mean()
        curves.append((mean.inv() * r).as_rotvec())
    return np.concatenate(curves, axis=1)  # frames x 3J


def npss(a, b):
    nper = min(64, len(a), len(b))
    _, pa = welch(a, axis=0, nperseg=nper)
    _, pb = welch(b, axis=0, nperseg=nper)
    sa, sb = pa.sum(axis=0), pb.sum(axis=0)
    keep = sa > 1e-12
    ca = np.cumsum(pa[:, keep] / sa[keep], axis=0)
    cb = np.cumsum(pb[:, keep] / np.maximum(sb[keep], 1e-300), axis=0)
    emd = np.abs(ca - cb).sum(axis=0)
    return float((emd * sa[keep]).sum() / sa[keep].sum())


def world_positions(b, names):
    """Forward kinematics of the joints whose names contain one of `names`."""
    js = b["joints"]
    n = len(b["values"])
    rots = rotations(b)
    glob_r, glob_p = [None] * len(js), [None] * len(js)
    for k, j in enumerate(js):
        pos_cols = {ch[0]: c for c, ch in zip(j["cols"], j["channels"]) if ch.endswith("position")}
        local = np.tile(j["offset"], (n, 1))
        if len(pos_cols) == 3:
            local = b["values"][:, [pos_cols["X"], pos_cols["Y"], pos_cols["Z"]]]
        r = rots[k] if rots[k] is not None else Rotation.identity(n)
        if j["parent"] < 0:
            glob_r[k], glob_p[k] = r, local
        else:
            p = j["parent"]
            glob_p[k] = glob_p[p] + glob_r[p].apply(local)
            glob_r[k] = glob_r[p] * r
    return {j["name"]: glob_p[k] for k, j in enumerate(js) if any(s in j["name"] for s in names)}


def root_ground(b):
    """Ground (x, z) path of the first joint whose position channels move, or None."""
    for j in b["joints"]:
        pc = {ch[0]: c for c, ch in zip(j["cols"], j["channels"]) if ch.endswith("position")}
        if len(pc) != 3:
            continue
        xz = b["values"][:, [pc["X"], pc["Z"]]]
        if np.abs(xz[-1] - xz[0]).sum() > 1e-6:
            return xz
    return None


def steady_frames(b, cycle):
    """Frames where the root travels at least half its median speed (over half a cycle, so the
    sway cancels): the walking, not a standing start or a stop."""
    xz = root_ground(b)
    n = len(b["values"])
    span = max(2, cycle // 2)
    if xz is None or n <= span:
        return np.ones(n, bool)
    speed = np.linalg.norm(xz[span:] - xz[:-span], axis=1)
    mask = np.zeros(n, bool)  # the span's centre frame
    mask[span // 2:span // 2 + len(speed)] = speed >= 0.5 * np.median(speed)
    # The outer half-spans take their nearest measured frame's verdict: a clip of about one
    # cycle (games105: 100 frames, half-spans of 24) would otherwise keep only its middle half.
    mask[:span // 2] = mask[span // 2]
    mask[span // 2 + len(speed):] = mask[span // 2 + len(speed) - 1]
    return mask


def foot_slide(b, frames=None, ground_velocity=None):
    """Mean horizontal foot speed while in contact, over `frames` (a mask; default all).
    ground_velocity (x, z per frame): the ground moves under the feet like a treadmill, for
    in-place output whose travel was removed (a planted foot then moves with the ground)."""
    feet = world_positions(b, ["Foot", "foot", "Ankle", "ankle"])
    speeds = []
    for name, p in feet.items():
        if "Toe" in name or "toe" in name:
            continue
        h = p[:, 1]
        lo, hi = h.min(), h.max()
        contact = h[:-1] < lo + 0.15 * (hi - lo)
        if frames is not None:
            contact &= frames[:-1]
        xz = p[:, [0, 2]]
        if ground_velocity is not None:
            xz = xz + np.arange(len(xz))[:, None] * np.asarray(ground_velocity)[None, :]
        v = np.linalg.norm(xz[1:] - xz[:-1], axis=1)
        if contact.any():
            speeds.append(v[contact].mean())
    return float(np.mean(speeds)) if speeds else float("nan")


def ground_velocity(b, frames):
    """Mean root ground velocity (x, z per frame) over the frames of the mask."""
    xz = root_ground(b)
    if xz is None:
        return np.zeros(2)
    idx = np.flatnonzero(frames)
    return (xz[idx[-1]] - xz[idx[0]]) / max(1, idx[-1] - idx[0])


def travel_per_cycle(b, cycle):
    for j in b["joints"]:
        pc = {ch[0]: c for c, ch in zip(j["cols"], j["channels"]) if ch.endswith("position")}
        if len(pc) != 3:
            continue
        xz = b["values"][:, [pc["X"], pc["Z"]]]
        if np.abs(xz[-1] - xz[0]).sum() < 1e-6:
            continue
        if len(xz) <= cycle:
            return np.linalg.norm(xz[-1] - xz[0]) * cycle / max(1, len(xz) - 1)
        d = np.linalg.norm(xz[cycle:] - xz[:-cycle], axis=1)
        return float(np.median(d))
    return 0.0


def travel_joint(b):
    """Index of the first joint whose ground position moves (the root's travel), or None."""
    for k, j in enumerate(b["joints"]):
        pc = {ch[0]: c for c, ch in zip(j["cols"], j["channels"]) if ch.endswith("position")}
        if len(pc) == 3 and np.abs(b["values"][-1, [pc["X"], pc["Z"]]] - b["values"][0, [pc["X"], pc["Z"]]]).sum() > 1e-6:
            return k
    return None


def headings(b):
    """Heading (radians about +Y, unwrapped) of the travel joint's world orientation per frame:
    the twist of its quaternion about the up axis; None without a travel joint."""
    k = travel_joint(b)
    if k is None:
        return None
    js, rots = b["joints"], rotations(b)
    chain = []
    while k >= 0:
        chain.append(k)
        k = js[k]["parent"]
    world = Rotation.identity(len(b["values"]))
    for j in reversed(chain):
        if rots[j] is not None:
            world = world * rots[j]
    q = world.as_quat()  # x, y, z, w
    return np.unwrap(2.0 * np.arctan2(q[:, 1], q[:, 3]))


def total_turn(b):
    """Heading change (degrees, about +Y) of the travel joint's world orientation from the first
    frame to the last: the twist of its quaternion about the up axis, unwrapped."""
    h = headings(b)
    if h is None:
        return 0.0
    return float(np.degrees(h[-1] - h[0]))


def final_direction(b, cycle):
    """Direction (degrees about +Y) the root travels over the last third of a cycle (about a
    step: a walk-turn-walk clip's straight end), or nan."""
    xz = root_ground(b)
    if xz is None or len(xz) < 2:
        return float("nan")
    d = xz[-1] - xz[max(0, len(xz) - 1 - max(2, cycle // 3))]
    return float(np.degrees(np.arctan2(d[0], d[1])))


def wraps(b_out):
    rc = [c for j in b_out["joints"] for c, ch in zip(j["cols"], j["channels"]) if ch.endswith("rotation")]
    v = b_out["values"][:, rc]
    return int((np.abs(np.diff(v, axis=0)) > 90).any(axis=1).sum())




def crossfade_concat(src_path, out_path, frames_out, loop_frames=None, blend=8):
    """Copies of the clip (or of its first loop_frames) joined with a linear blend of `blend`
    frames on the raw channel values after unwrapping Euler angles (what an animation tool's
    cycle/crossfade does on curves); root travel continues by offsetting positions."""
    text = open(src_path, "rb").read().decode("utf-8", "replace")
    head = text[:text.index("MOTION")]
    b = parse_bvh(src_path)
    v = b["values"].copy()
    rc = [c for j in b["joints"] for c, ch in zip(j["cols"], j["channels"]) if ch.endswith("rotation")]
    v[:, rc] = np.degrees(np.unwrap(np.radians(v[:, rc]), axis=0))
    clip = v if loop_frames is None else v[:loop_frames]
    root = b["joints"][0]
    pos = [c for j in b["joints"] for c, ch in zip(j["cols"], j["channels"]) if ch in ("Xposition", "Zposition")]
    out = clip.copy()
    while len(out) < frames_out + blend:
        nxt = clip.copy()
        nxt[:, pos] += out[-1, pos] - nxt[0, pos] + (out[-1, pos] - out[-2, pos])
        w = np.linspace(0, 1, blend + 2)[1:-1][:, None]
        mixed = (1 - w) * out[-blend:] + w * nxt[:blend]
        out = np.concatenate([out[:-blend], mixed, nxt[blend:]])
    out = out[:frames_out]
    del root
    with open(out_path, "w") as fh:
        fh.write(head + "MOTION\nFrames: %d\nFrame Time: %.7f\n" % (len(out), b["frame_time"]))
        for row in out:
            fh.write(" ".join("%.6g" % x for x in row) + "\n")


def measure(inp, out, cycle, cyclic, inplace=False, section=None):
    a, b = parse_bvh(inp), parse_bvh(out)
    ra, rb = rotations(a), rotations(b)
    sa, ja = frame_stats(ra)
    sb, jb = frame_stats(rb, cyclic)
    p_step, p_jump = np.percentile(sa, 99), np.percentile(ja, 99)
    over = np.zeros(len(sb), bool)
    over[:len(sb)] |= sb > p_step
    over[:len(jb)] |= jb > p_jump
    steady = steady_frames(a, cycle)
    if section is not None:  # a loop is compared with the input frames it repeats
        steady = np.zeros(len(a["values"]), bool)
        steady[section[0]:section[1]] = True
    # In-place output is compared with the input made in place by the same rule (the travel
    # joint's speed in its heading's frame, averaged over a cycle, removed; heading kept), so the
    # slide that removing the travel itself causes is not counted against the warp.
    slide_in = foot_slide(made_in_place(a, cycle) if inplace else a, steady)
    slide_out = foot_slide(b, steady if out == inp else None)
    return {
        "frames": len(b["values"]),
        "over_p99": 100.0 * over.mean(),
        "max_jump_ratio": float(jb.max() / p_jump) if p_jump > 0 else float("nan"),
        "wraps": wraps(b),
        "npss": npss(rotvec_curves(ra), rotvec_curves(rb)),
        "travel": travel_per_cycle(b, cycle) / max(1e-9, travel_per_cycle(a, cycle)),
        "slide": slide_out / max(1e-9, slide_in),
        "turn_in": total_turn(a),
        "turn_out": total_turn(b),
        # How far the output's last steps point from the input's (0: the same direction).
        "end_dir": (final_direction(b, cycle) - final_direction(a, cycle) + 180.0) % 360.0 - 180.0,
    }



# ---- Edge cases: transformed captures, seam peaks, travel speed, IK speed -----------------------
# (kept apart from the table above: its own functions and its own RESULTS.md section)

EDGE_FACTORS = (0.5, 1.5, 2.0, 3.5)


def write_bvh(src_path, out_path, values, frame_time):
    text = open(src_path, "rb").read().decode("utf-8", "replace")
    head = text[:text.index("MOTION")]
    with open(out_path, "w") as fh:
        fh.write(head + "MOTION\nFrames: %d\nFrame Time: %.9f\n" % (len(values), frame_time))
        for row in values:
            fh.write(" ".join("%.6f" % x for x in row) + "\n")


def resampled_values(b, times):
    """Channel values at input frame positions `times` (fractional): rotations by slerp of each
    joint's quaternion, written back in its Euler order continuous with the previous frame;
    positions linearly."""
    from scipy.spatial.transform import Slerp
    v = b["values"]
    n = len(v)
    frames = np.arange(n)
    out = np.empty((len(times), v.shape[1]))
    for c in range(v.shape[1]):
        out[:, c] = np.interp(times, frames, v[:, c])
    for j, r in zip(b["joints"], rotations(b)):
        if r is None:
            continue
        rc = [(c, ch[0]) for c, ch in zip(j["cols"], j["channels"]) if ch.endswith("rotation")]
        order = "".join(a for _, a in rc)
        e = Slerp(frames, r)(np.clip(times, 0, n - 1)).as_euler(order, degrees=True)
        e = np.degrees(np.unwrap(np.radians(e), axis=0))
        out[:, [c for c, _ in rc]] = e
    return out


def make_resampled(src, dst, fps, play=1.0):
    """src resampled to `fps`; play > 1 also plays it that many times faster (a walk with a
    cycle 1/play as long, as short as a run's)."""
    b = parse_bvh(src)
    n = len(b["values"])
    dur = (n - 1) * b["frame_time"]
    step = play / (fps * b["frame_time"])
    times = np.arange(0.0, n - 1 + 1e-9, step)
    del dur
    write_bvh(src, dst, resampled_values(b, times), 1.0 / fps)


def make_trimmed(src, dst, frames):
    b = parse_bvh(src)
    write_bvh(src, dst, b["values"][:frames], b["frame_time"])


def make_out_and_back(src, dst, turn_from, turn_to):
    """The straight walk src turned 180 degrees about the up axis between frames turn_from and
    turn_to (a smooth heading ramp applied to the travel joint's orientation and to its ground
    steps), so it walks out, turns on an arc and walks back."""
    b = parse_bvh(src)
    v = b["values"].copy()
    k = travel_joint(b)
    j = b["joints"][k]
    n = len(v)
    s = np.clip((np.arange(n) - turn_from) / float(turn_to - turn_from), 0.0, 1.0)
    h = np.pi * (3 * s ** 2 - 2 * s ** 3)
    turn = Rotation.from_rotvec(np.outer(h, [0.0, 1.0, 0.0]))
    pc = {ch[0]: c for c, ch in zip(j["cols"], j["channels"]) if ch.endswith("position")}
    xz = v[:, [pc["X"], pc["Z"]]]
    steps = np.diff(xz, axis=0)
    c, sn = np.cos(h[1:]), np.sin(h[1:])
    # R_y(h) on (x, z): x' = c x + s z, z' = -s x + c z.
    turned = np.stack([c * steps[:, 0] + sn * steps[:, 1], -sn * steps[:, 0] + c * steps[:, 1]], axis=1)
    v[:, [pc["X"], pc["Z"]]] = xz[0] + np.vstack([np.zeros(2), np.cumsum(turned, axis=0)])
    rc = [(cc, ch[0]) for cc, ch in zip(j["cols"], j["channels"]) if ch.endswith("rotation")]
    order = "".join(a for _, a in rc)
    r = turn * rotations(b)[k]
    v[:, [cc for cc, _ in rc]] = np.degrees(np.unwrap(np.radians(r.as_euler(order, degrees=True)), axis=0))
    write_bvh(src, dst, v, b["frame_time"])


def cycle_of(tf, path):
    info = json.loads(subprocess.run([tf, "cycle", path, "--json"], capture_output=True, text=True,
                                     check=True).stdout)
    return int(round(info["cycle_frames"])) if info["found"] else int(round(info["rate"]))


def edge_inputs(tf, tmp):
    """(label, path) of every walk in ../shared/media/motion, media/walk.bvh, and the
    transformed cases: a slow walk at 120 fps trimmed to just over two cycles, a brisk walk
    played 1.5x (a cycle of about 22 frames at 30 fps, as short as a run's), and a walk that
    goes out, turns 180 degrees and comes back, at 120 fps."""
    out = [(os.path.basename(p), p) for p in [os.path.join(ROOT, "media", "walk.bvh")] +
           [os.path.join(SHARED, w) for w in WALKS] if os.path.exists(p)]
    slow = os.path.join(SHARED, "bandai1_walk_normal_001.bvh")
    if os.path.exists(slow):
        full = os.path.join(tmp, "slow120_full.bvh")
        make_resampled(slow, full, 120.0)
        trimmed = os.path.join(tmp, "slow120_2cycles.bvh")
        make_trimmed(full, trimmed, int(2.2 * cycle_of(tf, full)))
        out.append(("bandai1 normal @120 fps, 2.2 cycles", trimmed))
    brisk = os.path.join(SHARED, "bandai1_walk_active_001.bvh")
    if os.path.exists(brisk):
        run = os.path.join(tmp, "brisk_x1.5.bvh")
        make_resampled(brisk, run, 30.0, play=1.5)
        out.append(("bandai1 active played x1.5 (run-like cycle)", run))
    straight = os.path.join(SHARED, "bandai2_walk_normal_001.bvh")
    if os.path.exists(straight):
        turned = os.path.join(tmp, "out_and_back30.bvh")
        make_out_and_back(straight, turned, 100, 150)
        back = os.path.join(tmp, "out_and_back120.bvh")
        make_resampled(turned, back, 120.0)
        out.append(("bandai2 out-and-back @120 fps (180 deg turn, frames 400-600)", back))
    return out


def without_heading(r):
    """r with its twist about +Y taken out (what is left: the tilt and sway)."""
    q = r.as_quat()  # x, y, z, w
    h = 2.0 * np.arctan2(q[:, 1], q[:, 3])
    return Rotation.from_rotvec(np.outer(-h, [0.0, 1.0, 0.0])) * r


def joint_steps(b, cyclic=False, heading_free=None):
    """Per rotating joint: its frame-to-frame rotation (rotvec, radians per frame). A loop
    (cyclic) is judged as a player that carries root motion plays it: the travel joint's heading
    continues at the wrap, so its steps are measured without it (its tilt and sway stay)."""
    ws = []
    travel = travel_joint(b) if (cyclic if heading_free is None else heading_free) else None
    for k, r in enumerate(rotations(b)):
        if r is None:
            ws.append(None)
            continue
        if k == travel:
            r = without_heading(r)
        nxt = r[np.r_[1:len(r), 0]] if cyclic else r[1:]
        cur = r if cyclic else r[:-1]
        ws.append((cur.inv() * nxt).as_rotvec())
    return ws


def peak_ratios(a, b, cyclic, frames=None, joints=None):
    """Largest output angular speed and acceleration of a joint over the input's own peak for
    that joint, the largest such ratio over the joints that move (input peak speed at least a
    tenth of the fastest joint's). frames: mask of output frames to consider (default all);
    joints: indices of the joints to consider (default all)."""
    wa, wb = joint_steps(a, heading_free=cyclic), joint_steps(b, cyclic)
    pa = [None if w is None else (np.linalg.norm(w, axis=1).max(),
                                  np.linalg.norm(np.diff(w, axis=0), axis=1).max()) for w in wa]
    top = max(p[0] for p in pa if p is not None)
    rs, ra = 0.0, 0.0
    for k, (p, w) in enumerate(zip(pa, wb)):
        if joints is not None and k not in joints:
            continue
        if p is None or p[0] < 0.1 * top:
            continue
        sp = np.linalg.norm(w, axis=1)
        dw = (np.roll(w, -1, axis=0) - w) if cyclic else np.diff(w, axis=0)
        ac = np.linalg.norm(dw, axis=1)
        if frames is not None:
            sp = sp[frames[:len(sp)]]
            ac = ac[frames[:len(ac)]]
        if len(sp):
            rs = max(rs, sp.max() / p[0])
        if len(ac):
            ra = max(ra, ac.max() / max(p[1], 1e-12))
    return rs, ra


def ik_ratios(a, b, free, cyclic, frames, joints):
    """What the foot lock's IK adds: over the frames it changed (mask) and the joints it turned,
    the largest ratio of the output's angular speed (acceleration) to the larger of the input's
    own peak for that joint and the same frame's without the lock (--feet free), so a seam the
    warp made fast is not counted against the IK."""
    wa, wb, wf = joint_steps(a, heading_free=cyclic), joint_steps(b, cyclic), joint_steps(free, cyclic)
    rs, ra = 0.0, 0.0
    for k in joints:
        if wa[k] is None:
            continue
        pa = np.linalg.norm(wa[k], axis=1).max(), np.linalg.norm(np.diff(wa[k], axis=0), axis=1).max()
        rates = []
        for w in (wb[k], wf[k]):
            dw = (np.roll(w, -1, axis=0) - w) if cyclic else np.diff(w, axis=0)
            rates.append((np.linalg.norm(w, axis=1), np.linalg.norm(dw, axis=1)))
        (sb, ab), (sf, af) = rates
        m = frames[:len(sb)]
        rs = max(rs, (sb[m] / np.maximum(pa[0], sf[m])).max(initial=0.0))
        m = frames[:len(ab)]
        ra = max(ra, (ab[m] / np.maximum(pa[1], af[m])).max(initial=0.0))
    return rs, ra


def mean_travel_speed(b, cycle):
    """Mean ground distance the root covers over a cycle (sway cancelled), over every span of
    the clip: slower while it turns, so a repeated turn lowers it."""
    xz = root_ground(b)
    if xz is None or len(xz) <= cycle:
        return float("nan")
    return float(np.linalg.norm(xz[cycle:] - xz[:-cycle], axis=1).mean())


def edge_measure(inp, out, free, cycle, cyclic, section=None):
    a, b = parse_bvh(inp), parse_bvh(out)
    speed, accel = peak_ratios(a, b, cyclic)
    ik_speed, ik_accel = float("nan"), float("nan")
    if free is not None:
        f = parse_bvh(free)
        if f["values"].shape == b["values"].shape:
            diff = np.abs(f["values"] - b["values"]) > 1e-4
            changed = diff.any(axis=1)
            near = changed | np.roll(changed, 1) | np.roll(changed, -1)
            moved = {k for k, j in enumerate(b["joints"]) if diff[:, j["cols"]].any()}
            if changed.any():
                ik_speed, ik_accel = ik_ratios(a, b, f, cyclic, near, moved)
            else:
                ik_speed, ik_accel = 0.0, 0.0
    steady = steady_frames(a, cycle)
    if section is not None:
        steady = np.zeros(len(a["values"]), bool)
        steady[section[0]:section[1]] = True
    slide_in = foot_slide(a, steady)
    slide_out = foot_slide(b)
    return {"frames": len(b["values"]), "speed": speed, "accel": accel, "ik_speed": ik_speed,
            "ik_accel": ik_accel,
            "travel": travel_per_cycle(b, cycle) / max(1e-9, travel_per_cycle(a, cycle)),
            "mean_speed": mean_travel_speed(b, cycle) / max(1e-9, mean_travel_speed(a, cycle)),
            "slide": slide_out / max(1e-9, slide_in), "turn_in": total_turn(a), "turn_out": total_turn(b)}


def edge_rows(tf, tmp):
    rows = []
    for label, path in edge_inputs(tf, tmp):
        cycle = cycle_of(tf, path)
        n = len(parse_bvh(path)["values"])
        tag = re.sub(r"[^A-Za-z0-9]+", "_", label)
        for factor in EDGE_FACTORS:
            outs = {}
            for feet in ("lock", "free"):
                outs[feet] = os.path.join(tmp, "%s_%g_%s.bvh" % (tag, factor, feet))
                r = subprocess.run([tf, "stretch", path, outs[feet], "--length", str(int(round(factor * n))),
                                    "--feet", feet], capture_output=True, text=True)
                if r.returncode != 0:
                    outs[feet] = None
                    err = r.stderr.strip()
            if outs["lock"] is None:
                rows.append((label, "x%g" % factor, cycle, None, err))
                continue
            rows.append((label, "x%g" % factor, cycle, edge_measure(path, outs["lock"], outs["free"], cycle, False), ""))
        outs = {}
        section = None
        for feet in ("lock", "free"):
            outs[feet] = os.path.join(tmp, "%s_loop_%s.bvh" % (tag, feet))
            r = subprocess.run([tf, "loop", path, outs[feet], "--cycles", "2", "--feet", feet],
                               capture_output=True, text=True)
            if r.returncode != 0:
                outs[feet] = None
                err = r.stderr.strip()
            elif feet == "lock":
                m_from = re.search(r"from frame (\d+), (\d+) frames", r.stdout)
                section = (int(m_from.group(1)), int(m_from.group(1)) + int(m_from.group(2))) if m_from else None
                if section and "best cycle, repeated" in r.stdout:
                    section = (section[0], section[0] + (section[1] - section[0]) // 2)
        if outs["lock"] is None:
            rows.append((label, "loop 2 cycles", cycle, None, err))
        else:
            meas = edge_measure(path, outs["lock"], outs["free"], cycle, True, section)
            a = parse_bvh(path)
            if section is not None:  # a loop's travel against the section it repeats
                sub = dict(a)
                sub["values"] = a["values"][section[0]:section[1]]
                meas["travel"] = travel_per_cycle(parse_bvh(outs["lock"]), cycle) / max(
                    1e-9, travel_per_cycle(sub, cycle))
            rows.append((label, "loop 2 cycles", cycle, meas, ""))
    return rows


def edge_table(rows):
    lines = ["| input | request | cycle | frames | speed peak / in | accel peak / in | IK speed / in | IK accel / in | travel/cycle out/in | mean speed out/in | foot slide out/in | turn out (in) deg |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    fmt = lambda x: "-" if x != x or x == 0.0 else "%.2f" % x
    for label, req, cycle, m, note in rows:
        if m is None:
            lines.append("| %s | %s | %d | | failed: %s | | | | | | | |" % (label, req, cycle, note.replace("|", "/")))
            continue
        lines.append("| %s | %s | %d | %d | %.2f | %.2f | %s | %s | %.3f | %.3f | %.2f | %.0f (%.0f) |" % (
            label, req, cycle, m["frames"], m["speed"], m["accel"], fmt(m["ik_speed"]), fmt(m["ik_accel"]),
            m["travel"], m["mean_speed"], m["slide"], m["turn_out"], m["turn_in"]))
    return lines


def edge_section(tf, tmp, before_tf=None):
    lines = [
             "## Motion at the edges: short cycles, 120 fps, out and back (bench/motion.py)", "",
             "Every walk (media/walk.bvh and those in ../shared/media/motion) and three transformed cases made",
             "by the bench itself: bandai1_walk_normal resampled to 120 fps (slerp) and trimmed to 2.2 cycles;",
             "bandai1_walk_active played 1.5x faster at 30 fps (a 22-frame cycle, a run's); bandai2_walk_normal",
             "turned 180 degrees on an arc over 50 of its frames (heading ramp on the travel joint and its",
             "ground steps) and resampled to 120 fps: it walks out, turns and walks back. `tfwarp stretch",
             "--length` (feet locked, the default) and `tfwarp loop --cycles 2`.",
             "speed / accel peak: the largest ratio, over the joints that move, of a joint's angular speed",
             "(acceleration) anywhere in the output to the input's own peak for that joint (loops cyclically:",
             "the wrap counts, and as a player carrying root motion plays them: the travel joint's heading",
             "continues at the wrap, so it is measured without its heading, in input and output). IK speed / accel: the same, over the frames the foot lock changed (the output",
             "against `--feet free`) and their neighbours, over the larger of the input's peak and the free",
             "output's rate at that frame (a fast seam is not the IK's); '-' where nothing was held.",
             "travel/cycle: median ground distance over one cycle span, output / input (loops: against the",
             "section they repeat); mean speed: the mean of the same spans (a turn repeated or dropped moves",
             "it; a straight cycle repeated in an out-and-back raises it, the input's turn being diluted).",
             "foot slide: mean horizontal ankle speed in contact, output / input's",
             "steady frames (loops: the section).", "",
             "What the after table changes: a clip continued by its own cycle (games105, one cycle and a",
             "few frames) starts each continuation with the clip's slope at that end and eases into the",
             "copy's (motion_warp.cpp, continue_by_cycle), so its seams no longer kink (accel 1.47 -> 1.00);",
             "a length off whole cycles by more than the plan's few jumps can share at an eighth of a cycle",
             "each is cut from the output's two ends instead (planner: trim_period_frames, motion only;",
             "bandai1_walk_active x0.5 dropped 73 frames in one jump, 9 off its cycle: speed 1.38 -> 1.05),",
             "a jump next to an edge window folds over all of it, not half (whole_edge_folds), and the turn",
             "a drop loses is put back where the turning is least, not next to the drop (kept_turn.cpp;",
             "bvhpython x0.5: 1.40 / 1.50 -> 1.08 / 1.07). Every row is now at or below 1.3x.",
             "Before these (the previous round): joins kept within the range the input shows at the frames",
             "they blend (join_overshoot.cpp), the foot lock's IK kept within the input's joint speed and",
             "acceleration (foot_lock.cpp, joint_rates.cpp), and windows that turn over 45 degrees never",
             "repeated while the clip has straight cycles (motion_warp.cpp, protect_turning_windows).",
             "Left: foot slide above the input's on some rows (bvhpython's loop 1.91: the IK's holds are",
             "eased out where they would turn a hip past its peak; spreading a hold over two or three times",
             "its span was tried and left it at 1.91 while pushing the out-and-back x1.5 / x2 IK to 1.99x;",
             "bandai1_walk_active x0.5 0.71 -> 1.04: its cut seam no longer slides 2x, so no contact is",
             "held; the 120 fps trimmed walk 1.09-1.55). The out-and-back x0.5 travels 0.84 per cycle (and",
             "0.84 over its one-cycle spans that turn under 20 degrees): x0.5 drops all four free windows,",
             "so what is left is the first edge window, the input's standing start (81 units a cycle over",
             "its first 234 frames against 133 steady), the turn (protected) and the last edge window; 5 %",
             "would need the turn or the standing start shortened.",
             "Measured and not taken (the previous round): landings chosen by velocity as well as value (each",
             "curve's central difference times window / 2 pi in the planner's join cost) left the three rows",
             "this round mends as they were, moved walk.bvh x2 accel 1.15 -> 1.00 and bandai2 x2 speed 1.08",
             "-> 1.02, and turned the synthetic out-and-back (tests/test_turning_windows.cpp) 211 degrees at x3.5."]
    if before_tf is not None:
        lines += ["", "Before (`--before`: a tfwarp built from main):", ""] + edge_table(edge_rows(before_tf, tmp))
    lines += ["", "After (`--tfwarp %s`):" % os.path.relpath(tf, ROOT), ""] + edge_table(edge_rows(tf, tmp))
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tfwarp", default=os.path.join(ROOT, "build", "tfwarp"))
    ap.add_argument("--results", default=os.path.join(HERE, "RESULTS.md"))
    ap.add_argument("--before", help="a tfwarp built from main, for the edge cases' 'before' table")
    ap.add_argument("--only", choices=("all", "edges"), default="all", help="edges: the edge-case section alone")
    args = ap.parse_args()
    tf = os.path.abspath(args.tfwarp)
    edge_tmp = tempfile.mkdtemp(prefix="tfwarp-motion-edges-")
    edges = edge_section(tf, edge_tmp, os.path.abspath(args.before) if args.before else None)
    print(edges)
    report.write_section("motion_edges", edges, args.results)
    if args.only == "edges":
        return
    files = [os.path.join(ROOT, "media", "walk.bvh")] + [os.path.join(SHARED, w) for w in WALKS]
    rows = []
    tmp = tempfile.mkdtemp(prefix="tfwarp-motion-")
    for path in files:
        if not os.path.exists(path):
            print("missing", path, file=sys.stderr)
            continue
        name = os.path.basename(path)
        info = json.loads(subprocess.run([tf, "cycle", path, "--json"], capture_output=True, text=True, check=True).stdout)
        rate = info["rate"]
        cycle = int(round(info["cycle_frames"])) if info["found"] else int(round(rate))
        n = len(parse_bvh(path)["values"])
        a = parse_bvh(path)
        rows.append((name, "input itself", "-", measure(path, path, cycle, False),
                     "%s" % ("%.1f" % info["cycle_frames"] if info["found"] else "none")))
        del a
        for factor in (2.0, 3.5):
            m = int(round(factor * n))
            for method, argv in (("tfwarp lct", ["--length", str(m)]),
                                 ("tfwarp resample", ["--length", str(m), "--method", "resample"])):
                out = os.path.join(tmp, "%s_%s_%g.bvh" % (name, method.split()[1], factor))
                r = subprocess.run([tf, "stretch", path, out] + argv, capture_output=True, text=True)
                if r.returncode != 0:
                    rows.append((name, method, "x%g" % factor, None, r.stderr.strip()))
                    continue
                rows.append((name, method, "x%g" % factor, measure(path, out, cycle, False), ""))
            out = os.path.join(tmp, "%s_xfade_%g.bvh" % (name, factor))
            crossfade_concat(path, out, m)
            rows.append((name, "crossfade concat", "x%g" % factor, measure(path, out, cycle, False), ""))
        for root in ("travel", "inplace"):
            out = os.path.join(tmp, "%s_loop_%s.bvh" % (name, root))
            r = subprocess.run([tf, "loop", path, out, "--cycles", "2", "--root", root], capture_output=True, text=True)
            if r.returncode != 0:
                rows.append((name, "tfwarp loop --root " + root, "2 cycles", None, r.stderr.strip()))
            else:
                m_from = re.search(r"from frame (\d+), (\d+) frames", r.stdout)
                section = (int(m_from.group(1)), int(m_from.group(1)) + int(m_from.group(2))) if m_from else None
                if section and "best cycle, repeated" in r.stdout:  # one input cycle, twice
                    section = (section[0], section[0] + (section[1] - section[0]) // 2)
                meas = measure(path, out, cycle, True, inplace=root == "inplace", section=section)
                if root == "inplace":
                    meas["travel"] = float("nan")
                rows.append((name, "tfwarp loop --root " + root, "2 cycles", meas, ""))
        if info["found"]:
            out = os.path.join(tmp, "%s_xfade_loop.bvh" % name)
            # Two cycles of the clip, or its one cycle twice when it holds fewer (games105).
            crossfade_concat(path, out, 2 * cycle, loop_frames=min(n, 2 * cycle + 8 if 2 * cycle + 8 <= n else cycle + 8))
            rows.append((name, "crossfade loop", "2 cycles", measure(path, out, cycle, True), ""))

    lines = ["## Motion: stretch and loop on real walks (bench/motion.py)", "",
             "Command (from the project root): `/usr/bin/python3 bench/motion.py --tfwarp %s`" % os.path.relpath(tf, ROOT), "",
             "Metric definitions: the docstring of bench/motion.py. 'over p99 %' for the input itself is the",
             "reference (about 1-2 %); loops are measured cyclically (the wrap counts as a frame step).",
             "",
             "Windows are phase-matched (libwarp/src/motion/motion_partition.cpp): every bound sits where the pose",
             "is most like itself one window later, window lengths within 6 % of the cycle, the first bound",
             "free, so the edge windows take a standing start and a 69-frame clip keeps one whole interior",
             "cycle; the planner lands each jump at its best lag (pose join cost). Before (fixed windows at",
             "multiples of the cycle): walk.bvh x3.5 8.2 % over p99, bandai2 x3.5 one seam at 1.10x p99,",
             "bvhpython x2 / x3.5 19.7 % / 52.3 %, games105 37.7 % / 64.8 %.",
             "",
             "Resample keeps the distance travelled over the whole clip, so per cycle of the input's cadence it",
             "covers 1/r of it (slow motion) and its spectrum moves down by r: the NPSS column shows what the",
             "cycle-repeating methods keep. Foot slide: the input reference is its steady walking (not",
             "media/walk.bvh's standing start), for loops the input section they repeat; in-place loops are",
             "compared with that section of the input made in place by the same rule as --root inplace",
             "(the travel joint's speed in its heading's frame, averaged over a cycle, removed; heading",
             "kept), so the slide the removal itself causes is not counted against the warp. Before, they",
             "were measured on a treadmill assumed to hold one heading (the input's travel per frame, laid",
             "along the output's mean heading), which does not hold where the in-place output turns.",
             "The same outputs (main's build), treadmill -> made in place: walk.bvh 1.01 -> 1.02, bandai1",
             "normal 1.09 -> 1.03, bandai1 active 1.13 -> 1.02, bandai2 1.10 -> 1.02, bvhpython 2.72 -> 0.30",
             "(its section turns: the made-in-place input keeps the turn, a treadmill cannot), games105",
             "0.81 -> 1.11.",
             "Planted feet (libwarp/src/motion/foot_lock.cpp, `--feet lock`, default): after the warp, a contact",
             "(ankle low, and slow or showing an input frame where that foot was planted) that slides more",
             "than twice the input's slide at the frames it shows is shrunk to the input's slide by two-bone",
             "leg IK, eased over 0.25 s; the rest keep their bytes. bvhpython x2 / x3.5 1.18 / 1.73 -> 0.71",
             "/ 0.92, its travel loop 3.20 -> 1.14, in place 5.36 -> 2.56; of the Bandai folds only those",
             "sliding over 2x are held (bandai1 active x2 / x3.5, bandai2 x2: 0.57 / 0.89 / 0.96 -> 0.52 /",
             "0.87 / 0.94, over p99 1.7 / 1.2 / 1.8 -> 1.7 / 1.2 / 2.0 %); holding those that slide",
             "1.1-2x too lifted the frames over p99 from 1.2-2.1 % to 2.4-3.3 %, at the landings.",
             "games105 (100 frames at 100 fps: one gait cycle and a few frames) is too short for the",
             "autocorrelation, which needs two cycles of a lag: its cycle, 96.5 frames, is found where the",
             "legs' pose and velocity come back to themselves (detect_closing_cycle, lags beyond half the",
             "clip; confidence 0.68 / 0.94 for the left / right leg). The clip holds only 3-4 frames past",
             "its cycle, so a fold on the clip alone has a radius of 2 frames, which cannot hide the residue",
             "by which the cycle fails to close (0.074 rad RMS over the joints = 3.1x the input's p99 pose",
             "step, at the best lag): the clip is continued at both ends by its own cycle (poses",
             "level-matched, rates as they are), which only the folds read, and the fold then spreads the",
             "residue over its full 48-frame radius. Its one interior window [1, 98) is repeated whole and",
             "the output cut at the requested length (whole copies; landing the exact length would move",
             "every jump off the cycle). Before: no cycle found, the no-cycle fallback (x2 / x3.5: 9.5 % /",
             "18.9 % over p99, foot slide 3.5x / 4.9x) and no loop. Its max jump 1.09 is the input's own",
             "frame 90, copied.",
             "bvhpython (69 frames at 30 fps, cycle 34.3) turns 180 degrees during frames 10-56; its",
             "straight walking is frames 0-9 and 57-68, a third of a cycle each, so every whole-cycle",
             "window turns 74-143 degrees and the one the folds allow, [17, 51), 134: whole cycles alone",
             "repeat the turn (before: x2 / x3.5 turned 470 / 907 degrees, the character walking off the",
             "wrong way, and planted feet slid 1.99 / 2.65x the input's, because each repeat joins two",
             "phases of a slowing turn). Now the turn happens once (libwarp/src/motion/turn_budget.cpp): output",
             "frames that show an input frame a second time (or stand next to a drop) get a weight ramped",
             "in and out over half a cycle, and their slow turning (the rate's one-cycle mean, so each",
             "step's hip sway stays) is scaled by one factor so that the output turns as the input",
             "(x2 / x3.5: 0.91 / 0.96 of the copies' slow turn taken out); the root's ground position is",
             "then moved against the step of the foot in contact (the stiller of two), so the removed turn",
             "becomes a rotation about the stance foot. Only outputs whose turn differs from the input's",
             "by more than 45 degrees are touched: every other walk here (their repeats move the heading",
             "by up to 21 degrees) keeps its bytes at x0.6, x2 and x3.5. bvhpython x0.6 (a drop: 56",
             "degrees before) now turns 180, foot slide 2.29 -> 0.28x. 'turn out (in)': the travel",
             "joint's heading change, first frame to last; 'end direction off': the output's last third",
             "of a cycle of travel against the input's. What is left on bvhpython: foot slide 1.2 / 1.7x",
             "the input's, from the folds (they join feet planted at different places, so for a few",
             "frames at each join both feet are low and move apart; moving the root cannot hold both);",
             "travel per cycle 0.93 / 0.97 (the input's cycle is measured on a curved path, the output's",
             "repeats walk straight). The 2-cycle loop is unchanged: in place it is seamless, with travel",
             "the heading snaps back by the 282 degrees two cycles turn at the wrap (max jump 3.65x p99), which tfwarp loop now says.",
             "The kick (bandai1_kick_normal_001, not a walk and not in the table) turns 1079 degrees and",
             "now keeps them (before: x2 / x3.5 1292 / 1739).",
             "Foot slide reference: the input's steady frames, the outer half-cycle of the clip taking the",
             "verdict of its nearest measured frame (before, it was left out: a one-cycle clip kept only",
             "its middle half; the Bandai stretch rows moved by -0.03..+0.02, bvhpython's reference now",
             "includes its straight ends: 1.28 / 1.70 before for x2 / x3.5 with the old reference).", "",
             "Joins kept within the input's range, the IK kept within the input's joint rates and turning",
             "windows left unrepeated (section motion_edges below) move these rows: bvhpython x2 / x3.5 foot",
             "slide 0.71 / 0.92 -> 0.87 / 1.02, its loops 1.14 / 2.56 -> 1.91 / 3.82 (the lock's holds there",
             "would accelerate a hip up to 27 % past the input's peak, so they are eased out), bandai1 active",
             "x2 0.52 -> 0.84, games105 0.98 -> 0.77; NPSS moves by under 0.03 (bvhpython's loop 0.41 -> 0.35).", "",
             "| file | method | request | cycle | frames | over p99 % | max jump / p99 | wraps | NPSS | travel/cycle out/in | foot slide out/in | turn out (in) deg | end direction off deg |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, method, req, m, note in rows:
        if m is None:
            lines.append("| %s | %s | %s | | | failed: %s | | | | | | | |" % (name, method, req, note.replace("|", "/")))
            continue
        lines.append("| %s | %s | %s | %s | %d | %.1f | %.2f | %d | %.4f | %.3f | %.2f | %.0f (%.0f) | %.0f |" % (
            name, method, req, note, m["frames"], m["over_p99"], m["max_jump_ratio"], m["wraps"], m["npss"],
            m["travel"], m["slide"], m["turn_out"], m["turn_in"], m["end_dir"]))
    section = "\n".join(lines)
    print(section)
    report.write_section("motion", section, args.results)


# ---- The answered questions, any factor and plausible group cycles (section motion-answers) ----
# Run with --answers: `/usr/bin/python3 bench/motion.py --answers --tfwarp build/tfwarp`.

def run_tf(tf, argv):
    return subprocess.run([tf] + argv, capture_output=True, text=True)


def travel_cols(b):
    k = travel_joint(b)
    if k is None:
        return None
    pc = {ch[0]: c for c, ch in zip(b["joints"][k]["cols"], b["joints"][k]["channels"]) if ch.endswith("position")}
    return pc["X"], pc["Y"], pc["Z"]


def pose_curves(b):
    """Rotation vectors of every joint but the travel joint (frames x 3J): the pose without the
    root's heading, by which an output frame is matched to the input frame it shows."""
    k = travel_joint(b)
    rots = rotations(b)
    return np.concatenate([r.as_rotvec() for j, r in enumerate(rots) if r is not None and j != k], axis=1)


def shown_input_frames(a, b):
    """The input frame each output frame shows: the nearest input pose (joint rotations only)."""
    pa, pb = pose_curves(a), pose_curves(b)
    d = ((pb[:, None, :] - pa[None, :, :]) ** 2).sum(axis=2)
    return d.argmin(axis=1)


def ground_speed(b):
    xz = root_ground(b)
    v = np.linalg.norm(np.diff(xz, axis=0), axis=1)
    return np.append(v, v[-1])


def turn_once_rows(tf, path):
    """Turn-once checks: mean travel speed of the output against the input's mean over the
    frames the output shows (within 10 %), and the output's turn against the input's (+-10 deg)."""
    a = parse_bvh(path)
    n = len(a["values"])
    rows = []
    for factor in (0.5, 2.0, 3.5):
        out = tempfile.mktemp(suffix=".bvh", prefix="tfwarp-turn-")
        r = run_tf(tf, ["stretch", path, out, "--factor", str(factor)])
        if r.returncode != 0:
            rows.append((os.path.basename(path), "x%g" % factor, None, r.stderr.strip()))
            continue
        b = parse_bvh(out)
        src = shown_input_frames(a, b)
        speed_in = ground_speed(a)[src].mean()
        speed_out = ground_speed(b).mean()
        rows.append((os.path.basename(path), "x%g" % factor, {
            "frames": len(b["values"]), "speed": speed_out / speed_in, "turn_in": total_turn(a),
            "turn_out": total_turn(b), "distinct": len(set(src.tolist())), "n": n}, ""))
        os.remove(out)
    return rows


def body_frame_rotations(b):
    """Per joint rotations as a player with root motion on sees them: the travel joint's world
    orientation with its heading taken out (its tilt), the others as they are."""
    k = travel_joint(b)
    rots = rotations(b)
    if k is None:
        return [r for r in rots if r is not None]
    h = headings(b)
    heading = Rotation.from_rotvec(np.outer(h, [0.0, 1.0, 0.0]))
    out = []
    for j, r in enumerate(rots):
        if r is None:
            continue
        out.append(heading.inv() * r if j == k else r)
    return out


def root_velocities(b):
    """Forward and sideways speed in the heading's frame, height and turning rate per frame
    (frames x 4), or None without travel."""
    cols = travel_cols(b)
    if cols is None:
        return None
    v = b["values"]
    h = headings(b)
    d = np.diff(v[:, [cols[0], cols[2]]], axis=0)
    c, s = np.cos(h[:-1]), np.sin(h[:-1])
    fwd = s * d[:, 0] + c * d[:, 1]
    side = c * d[:, 0] - s * d[:, 1]
    return np.stack([fwd, side, v[:-1, cols[1]], np.diff(h)], axis=1)


def seam_ratios(a, b):
    """Wrap of loop b measured as played with root motion on, against input a's own 99th
    percentile: body-frame rotation step and velocity jump at the wrap, root velocity jump."""
    ra, rb = body_frame_rotations(a), body_frame_rotations(b)
    sa, ja = frame_stats(ra)
    sb, jb = frame_stats(rb, cyclic=True)
    n = len(sb)
    wrap = [n - 2, n - 1, 0]
    out = {"rot_step": float(sb[n - 1] / np.percentile(sa, 99)),
           "rot_jump": float(max(jb[i] for i in wrap) / np.percentile(ja, 99))}
    va, vb = root_velocities(a), root_velocities(b)
    if va is not None and vb is not None:
        # vb's last row is the step n-2 -> n-1 and its first 0 -> 1; the wrap's own step n-1 -> 0
        # has no body-frame velocity in the file (its positions snap back), so the two steps
        # around it are compared, against the input's own change over two steps.
        scale = np.maximum(va.std(axis=0), 1e-9)
        ja_v = np.abs(va[2:] - va[:-2]) / scale
        p99 = np.percentile(ja_v.max(axis=1), 99)
        jump = np.abs(vb[0] - vb[-1]) / scale
        out["root_jump"] = float(jump.max() / p99)
    # The old measure, heading snap-back included: world rotations, wrap step.
    sw, jw = frame_stats(rotations(b), cyclic=True)
    saw, jaw = frame_stats(rotations(a))
    out["world_jump"] = float(max(jw[i] for i in wrap) / np.percentile(jaw, 99))
    return out


def loop_seam_rows(tf, path):
    rows = []
    a = parse_bvh(path)
    for root in ("travel", "inplace"):
        out = tempfile.mktemp(suffix=".bvh", prefix="tfwarp-loop-")
        r = run_tf(tf, ["loop", path, out, "--cycles", "2", "--root", root])
        if r.returncode != 0:
            rows.append((os.path.basename(path), root, None, r.stderr.strip()))
            continue
        b = parse_bvh(out)
        m = seam_ratios(a, b)
        m["turn"] = total_turn(b)
        rows.append((os.path.basename(path), root, m, ""))
        os.remove(out)
    return rows


def moving_mean(x, span):
    """Mean of x over the span centred on each frame, clipped to the clip (the whole clip's mean
    when span is 0 or longer than it)."""
    n = len(x)
    if span <= 0 or span >= n:
        return np.full(n, x.mean())
    c = np.concatenate([[0.0], np.cumsum(x)])
    h = span // 2
    a = np.maximum(np.arange(n) - h, 0)
    e = np.minimum(np.arange(n) + h + 1, n)
    return (c[e] - c[a]) / (e - a)


def made_in_place(b, span=0):
    """b with its ground travel removed by the rule --root inplace states: the travel joint's
    speed in its own heading's frame, averaged over `span` frames (a cycle, as a stretch does),
    taken out of every step, the heading kept."""
    cols = travel_cols(b)
    if cols is None:
        return b
    v = b["values"].copy()
    xz = v[:, [cols[0], cols[2]]]
    h = headings(b)
    d = np.diff(xz, axis=0)
    c, s = np.cos(h[:-1]), np.sin(h[:-1])
    fwd = s * d[:, 0] + c * d[:, 1]
    side = c * d[:, 0] - s * d[:, 1]
    fwd -= moving_mean(fwd, span)
    side -= moving_mean(side, span)
    step = np.stack([s * fwd + c * side, c * fwd - s * side], axis=1)
    xz2 = np.vstack([xz[:1], xz[:1] + np.cumsum(step, axis=0)])
    v[:, cols[0]], v[:, cols[2]] = xz2[:, 0], xz2[:, 1]
    return dict(b, values=v)


def in_place_rows(tf, path, cycle):
    """In-place outputs' foot slide against the input made in place by the same rule (over the
    input's steady frames), and their turn against the input's."""
    a = parse_bvh(path)
    a_in_place = made_in_place(a, cycle)
    steady = steady_frames(a, cycle)
    ref = foot_slide(a_in_place, steady)
    rows = []
    for what, argv in (("x2", ["stretch", "--factor", "2"]), ("loop 2", ["loop", "--cycles", "2"])):
        out = tempfile.mktemp(suffix=".bvh", prefix="tfwarp-inplace-")
        r = run_tf(tf, [argv[0], path, out] + argv[1:] + ["--root", "inplace"])
        if r.returncode != 0:
            rows.append((os.path.basename(path), what, None, r.stderr.strip()))
            continue
        b = parse_bvh(out)
        xz = root_ground(b)
        span = np.ptp(xz, axis=0).max() if xz is not None else 0.0
        travel_xz = root_ground(a)
        rows.append((os.path.basename(path), what, {
            "slide": foot_slide(b) / max(1e-9, ref), "turn_in": total_turn(a), "turn_out": total_turn(b),
            "span": span / max(1e-9, np.ptp(travel_xz, axis=0).max())}, ""))
        os.remove(out)
    return rows


def factor_rows(tf, path, cycle):
    a = parse_bvh(path)
    n = len(a["values"])
    rows = []
    for factor in (0.05, 0.1, 10.0, 30.0):
        out = tempfile.mktemp(suffix=".bvh", prefix="tfwarp-factor-")
        r = run_tf(tf, ["stretch", path, out, "--factor", str(factor)])
        if r.returncode != 0:
            rows.append((os.path.basename(path), "x%g" % factor, None, r.stderr.strip().splitlines()[-1]))
            continue
        m = measure(path, out, cycle, False)
        m["exact"] = m["frames"] == int(round(factor * n))
        jumps = re.search(r"(\d+) jumps", r.stdout)
        m["jumps"] = int(jumps.group(1)) if jumps else -1
        rows.append((os.path.basename(path), "x%g" % factor, m, ""))
        os.remove(out)
    return rows


def sync_short_row(tf):
    """sync media/walk.bvh to a voice of a sixth of its length (factor about 0.16)."""
    walk = os.path.join(ROOT, "media", "walk.bvh")
    voice = tempfile.mktemp(suffix=".wav", prefix="tfwarp-voice-")
    out = tempfile.mktemp(suffix=".bvh", prefix="tfwarp-sync-")
    subprocess.run(["sox", os.path.join(ROOT, "media", "voice.wav"), voice, "trim", "0", "0.92"], check=True)
    r = run_tf(tf, ["sync", walk, out, "--to", voice])
    note = r.stderr.strip().splitlines()[-1] if r.returncode else r.stdout.strip()
    frames = len(parse_bvh(out)["values"]) if r.returncode == 0 else 0
    for f in (voice, out):
        if os.path.exists(f):
            os.remove(f)
    return r.returncode, frames, note


def group_cycle_rows(tf, path):
    info = json.loads(run_tf(tf, ["cycle", path, "--json"]).stdout)
    return info


def answers_main(args):
    tf = os.path.abspath(args.tfwarp)
    files = [os.path.join(ROOT, "media", "walk.bvh")] + [os.path.join(SHARED, w) for w in WALKS]
    files = [f for f in files if os.path.exists(f)]
    cycles = {}
    for f in files:
        info = json.loads(run_tf(tf, ["cycle", f, "--json"]).stdout)
        cycles[f] = int(round(info["cycle_frames"])) if info["found"] else int(round(info["rate"]))
    label = args.label or os.path.relpath(tf, ROOT)
    L = ["### %s (`%s`)" % (label, os.path.relpath(tf, ROOT) if tf.startswith(ROOT) else tf), ""]
    L += ["Turn once (bvhpython: every cycle holds part of the 180-degree pivot). speed: output's mean",
          "ground speed / the input's mean over the input frames the output shows (each output frame",
          "matched to the nearest input pose); pass: within 10 % and turn within 10 degrees.", "",
          "| file | request | frames | input frames shown | speed out/in | turn out (in) deg | pass |",
          "|---|---|---|---|---|---|---|"]
    for name, req, m, note in turn_once_rows(tf, os.path.join(SHARED, "bvhpython_test_freebvh.bvh")):
        if m is None:
            L.append("| %s | %s | failed: %s | | | | |" % (name, req, note))
            continue
        ok = abs(m["speed"] - 1) <= 0.10 and abs(m["turn_out"] - m["turn_in"]) <= 10
        L.append("| %s | %s | %d | %d of %d | %.3f | %.0f (%.0f) | %s |" % (
            name, req, m["frames"], m["distinct"], m["n"], m["speed"], m["turn_out"], m["turn_in"], "yes" if ok else "no"))
    L += ["", "Loop seams as played with root motion on (2 cycles): body-frame rotations (the travel joint's",
          "heading taken out) and root velocities (forward, sideways, height, turning rate), at the wrap,",
          "over the input's own 99th percentile; world: the old measure, heading snap-back included.", "",
          "| file | root | rotation step / p99 | rotation jump / p99 | root velocity jump / p99 | world jump / p99 | loop turn deg |",
          "|---|---|---|---|---|---|---|"]
    for f in files:
        for name, root, m, note in loop_seam_rows(tf, f):
            if m is None:
                L.append("| %s | %s | failed: %s | | | | |" % (name, root, note))
                continue
            L.append("| %s | %s | %.2f | %.2f | %.2f | %.2f | %.0f |" % (
                name, root, m["rot_step"], m["rot_jump"], m.get("root_jump", float("nan")), m["world_jump"], m["turn"]))
    L += ["", "In place: foot slide against the input made in place by the same rule (its speed in its own",
          "heading's frame, the moving mean over a cycle, removed; heading kept), over the input's steady",
          "frames; ground span: the output root's largest ground extent / the input's.", "",
          "| file | request | foot slide out/in-place in | turn out (in) deg | ground span out/in |",
          "|---|---|---|---|---|"]
    for f in files:
        for name, what, m, note in in_place_rows(tf, f, cycles[f]):
            if m is None:
                L.append("| %s | %s | failed: %s | | |" % (name, what, note))
                continue
            L.append("| %s | %s | %.2f | %.0f (%.0f) | %.3f |" % (name, what, m["slide"], m["turn_out"], m["turn_in"], m["span"]))
    L += ["", "Any factor (metrics as in the motion section above).", "",
          "| file | request | frames exact | jumps | over p99 % | max jump / p99 | travel/cycle out/in | foot slide out/in |",
          "|---|---|---|---|---|---|---|---|"]
    for f in files:
        for name, req, m, note in factor_rows(tf, f, cycles[f]):
            if m is None:
                L.append("| %s | %s | failed: %s | | | | | |" % (name, req, note.replace("|", "/")))
                continue
            L.append("| %s | %s | %s | %d | %.1f | %.2f | %.3f | %.2f |" % (
                name, req, "yes" if m["exact"] else "no", m["jumps"], m["over_p99"], m["max_jump_ratio"], m["travel"], m["slide"]))
    rc, frames, note = sync_short_row(tf)
    L += ["", "`sync media/walk.bvh --to` a 0.92 s voice (factor 0.16): exit %d, %d frames: %s" % (rc, frames, note.replace("|", "/"))]
    info = group_cycle_rows(tf, os.path.join(ROOT, "media", "walk.bvh"))
    L += ["", "`cycle media/walk.bvh`: window from %s (%s); %s" % (
        info.get("driving_group"), info.get("driving_reason", "no reason given"),
        ", ".join("%s %.2f frames (%.2f%s)" % (g["name"], g["cycle_frames"], g["confidence"],
                                              ", " + g["from_gait"] if g.get("from_gait") else "")
                  for g in info["groups"]))]
    return "\n".join(L)


def answers(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--answers", action="store_true")
    ap.add_argument("--tfwarp", default=os.path.join(ROOT, "build", "tfwarp"))
    ap.add_argument("--before", help="a build to measure first, as 'before' (e.g. main's)")
    ap.add_argument("--label", default="")
    ap.add_argument("--results", default=os.path.join(HERE, "RESULTS.md"))
    args = ap.parse_args(argv)
    parts = []
    if args.before:
        parts.append(answers_main(argparse.Namespace(tfwarp=args.before, label="before")))
    parts.append(answers_main(argparse.Namespace(tfwarp=args.tfwarp, label="after" if args.before else args.label)))
    section = "\n".join(["## Motion: turn once, loop seams with root motion, in place, any factor (bench/motion.py --answers)", "",
                          "Command: `/usr/bin/python3 bench/motion.py --answers --tfwarp build/tfwarp --before MAIN/build/tfwarp`",
                          "(before: the build of main before these changes; after: this one).", "",
                          "- Turn once: a clip whose every cycle holds part of a one-off event is judged by its mean speed",
                          "  over the input frames the output shows (within 10 %) and its turn (within 10 degrees); clips",
                          "  with a whole event-free cycle keep the 5 % travel rule (motion section above).",
                          "- Loops are judged as a player with root motion on plays them: heading and position continue",
                          "  at the wrap, so the wrap is measured on body-frame rotations and root velocities, and the",
                          "  heading snap-back is left out as the position's is (the world column shows it: bvhpython's",
                          "  loop turns 282 degrees and is not straightened).",
                          "- In place removes the ground travel only and keeps the heading; foot slide is compared with",
                          "  the input made in place by the same rule (its travel speed in its own heading's frame, the",
                          "  moving mean over a cycle, removed), not with a treadmill. A turning clip in place now turns",
                          "  as the input (bvhpython x2: 180 degrees; before 5).",
                          "- Any factor: below one cycle the output is the steadiest run of input frames (0 jumps; media/",
                          "  walk.bvh x0.1 is input frames 103-119 exactly), from one cycle up whole cycles are dropped or",
                          "  repeated; 0.05 and 30 were refused before. Foot slide of outputs of 3-10 frames is not",
                          "  meaningful (a handful of contact frames against the output's own height range).",
                          "- Group cycles: a group that is not a leg whose own strongest lag is none of the periods it",
                          "  may move at (arms: the gait cycle; spine, head: it or half) is reported at the one its curves'",
                          "  autocorrelation supports; the most confident of the agreeing legs sets the window.", "",
                          "Summary, before -> after: bvhpython x0.5 turns 132 -> 180 degrees (x2, x3.5: 180 both; speed",
                          "0.95 / 0.93 / 0.91 -> 0.98 / 0.93 / 0.91 of the frames shown); bvhpython x2 in place turns 5 -> 180,",
                          "its ground span 0.79 -> 0.39 of the input's; loop wraps with root motion on: rotation jump",
                          "<= 1.02x and root velocity jump <= 0.89x the input's p99 on every walk (travel loops unchanged;",
                          "the old world measure put bvhpython's at 3.64x, the heading snap-back); walk.bvh x0.1: 3 jumps,",
                          "50 % of frames over p99, max jump 22.7x -> 0 jumps, 0 %, 0.75x; x0.05 and x30 refused -> exact;",
                          "sync to a 0.92 s voice refused -> 28 frames; cycle media/walk.bvh: right_arm 9.58 -> 31.63 frames,",
                          "spine 8.94 -> 31.63 (gait), window from right_leg (0.99) -> left_leg (1.00).", ""]
                         + ["\n\n".join(parts)])
    print(section)
    report.write_section("motion-answers", section, args.results)


if __name__ == "__main__":
    if "--answers" in sys.argv[1:]:
        answers(sys.argv[1:])
    else:
        main()
