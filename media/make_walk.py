#!/usr/bin/python3
"""Writes media/walk.bvh: a procedurally animated walking skeleton (Y up, facing +Z, cm) with
captured-style jitter, so README examples can show `stretch` and `loop` on motion without the
shared mocap files. Deterministic (fixed seed). Usage: media/make_walk.py [OUT]"""
import math
import random
import sys

FPS = 30
CYCLE = 32          # frames per gait cycle (two steps)
CYCLES = 5
START = 12          # frames of standing before the walk starts (a one-off event)
SPEED = 130.0 / CYCLE  # cm per frame once walking

# name, parent, offset
JOINTS = [
    ("Hips", None, (0, 95, 0)),
    ("Spine", "Hips", (0, 10, 0)),
    ("Chest", "Spine", (0, 20, 0)),
    ("Neck", "Chest", (0, 18, 0)),
    ("Head", "Neck", (0, 10, 0)),
    ("LeftShoulder", "Chest", (4, 15, 0)),
    ("LeftArm", "LeftShoulder", (14, 0, 0)),
    ("LeftForeArm", "LeftArm", (0, -28, 0)),
    ("LeftHand", "LeftForeArm", (0, -25, 0)),
    ("RightShoulder", "Chest", (-4, 15, 0)),
    ("RightArm", "RightShoulder", (-14, 0, 0)),
    ("RightForeArm", "RightArm", (0, -28, 0)),
    ("RightHand", "RightForeArm", (0, -25, 0)),
    ("LeftUpLeg", "Hips", (9, -5, 0)),
    ("LeftLeg", "LeftUpLeg", (0, -42, 0)),
    ("LeftFoot", "LeftLeg", (0, -42, 0)),
    ("LeftToeBase", "LeftFoot", (0, -6, 12)),
    ("RightUpLeg", "Hips", (-9, -5, 0)),
    ("RightLeg", "RightUpLeg", (0, -42, 0)),
    ("RightFoot", "RightLeg", (0, -42, 0)),
    ("RightToeBase", "RightFoot", (0, -6, 12)),
]
END_SITES = {"Head": (0, 12, 0), "LeftHand": (0, -8, 0), "RightHand": (0, -8, 0),
             "LeftToeBase": (0, 0, 5), "RightToeBase": (0, 0, 5)}


def children(name):
    return [j for j in JOINTS if j[1] == name]


def hierarchy(out, joint, depth):
    name, parent, off = joint
    pad = "\t" * depth
    out.append(f"{pad}{'ROOT' if parent is None else 'JOINT'} {name}")
    out.append(pad + "{")
    out.append(f"{pad}\tOFFSET {off[0]:.2f} {off[1]:.2f} {off[2]:.2f}")
    if parent is None:
        out.append(f"{pad}\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation")
    else:
        out.append(f"{pad}\tCHANNELS 3 Zrotation Xrotation Yrotation")
    for c in children(name):
        hierarchy(out, c, depth + 1)
    if name in END_SITES:
        e = END_SITES[name]
        out.append(f"{pad}\tEnd Site")
        out.append(pad + "\t{")
        out.append(f"{pad}\t\tOFFSET {e[0]:.2f} {e[1]:.2f} {e[2]:.2f}")
        out.append(pad + "\t}")
    out.append(pad + "}")


def main():
    out_path = sys.argv[1] if len(sys.argv) > 1 else "media/walk.bvh"
    rng = random.Random(1999)
    frames = START + CYCLE * CYCLES
    lines = ["HIERARCHY"]
    hierarchy(lines, JOINTS[0], 0)
    lines += ["MOTION", f"Frames: {frames}", f"Frame Time: {1.0 / FPS:.7f}"]
    z = 0.0
    # Slow drifts and per-frame jitter, as marker-based capture has.
    drift = {j[0]: [0.0, 0.0, 0.0] for j in JOINTS}
    for f in range(frames):
        walking = min(1.0, max(0.0, (f - START) / 8.0))  # eases in over 8 frames
        ph = 2 * math.pi * (f - START) / CYCLE
        z += SPEED * walking
        rot = {}
        hip = 25 * math.sin(ph) * walking
        knee = (30 + 30 * math.sin(ph - 1.2)) * walking
        # (Z, X, Y) degrees; legs and arms swing about X.
        rot["LeftUpLeg"] = (0, -hip, 0)
        rot["RightUpLeg"] = (0, hip, 0)
        rot["LeftLeg"] = (0, max(0.0, knee), 0)
        rot["RightLeg"] = (0, max(0.0, (30 + 30 * math.sin(ph + math.pi - 1.2)) * walking), 0)
        rot["LeftFoot"] = (0, -10 * math.sin(ph + 0.6) * walking, 0)
        rot["RightFoot"] = (0, 10 * math.sin(ph + 0.6) * walking, 0)
        arm = 20 * math.sin(ph) * walking
        rot["LeftArm"] = (-80, arm, 0)
        rot["RightArm"] = (80, -arm, 0)
        rot["LeftForeArm"] = (0, -15 - 10 * max(0.0, math.sin(ph)) * walking, 0)
        rot["RightForeArm"] = (0, -15 - 10 * max(0.0, -math.sin(ph)) * walking, 0)
        rot["Spine"] = (2 * math.sin(2 * ph) * walking, 3 * walking, 4 * math.sin(ph) * walking)
        rot["Chest"] = (0, 0, -6 * math.sin(ph) * walking)
        rot["Neck"] = (0, -2 * walking, 2 * math.sin(ph) * walking)
        hips_rot = (3 * math.sin(ph) * walking, 2 * math.sin(2 * ph) * walking, 5 * math.sin(ph) * walking)
        height = 95 - 2.0 * math.cos(2 * ph) * walking
        sway = 2.5 * math.sin(ph) * walking
        row = [sway + rng.gauss(0, 0.05), height + rng.gauss(0, 0.05), z + rng.gauss(0, 0.05)]
        row += [a + rng.gauss(0, 0.15) for a in hips_rot]
        for name, parent, _ in JOINTS[1:]:
            d = drift[name]
            for k in range(3):
                d[k] = 0.97 * d[k] + rng.gauss(0, 0.08)
            zr, xr, yr = rot.get(name, (0, 0, 0))
            # Channels are Z X Y; the "x" swing of a leg is a rotation about X.
            row += [zr + d[0] + rng.gauss(0, 0.12), xr + d[1] + rng.gauss(0, 0.12), yr + d[2] + rng.gauss(0, 0.12)]
        lines.append(" ".join(f"{v:.4f}" for v in row))
    with open(out_path, "w") as fh:
        fh.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
