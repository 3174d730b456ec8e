#!/usr/bin/python3
"""Motion speed: a 100,000-frame, 60-joint procedural walk (BVH, made by this script in a
temporary directory) stretched x2 with `tfwarp stretch big.bvh out.bvh --factor 2`, whole
process; and BVH parse/format against a plain strtod loop over the same numbers
(bench/bvh_parse_speed.cpp, compiled by this script against the build's static libraries).
Writes section 'speed_motion' of bench/RESULTS.md.

  /usr/bin/python3 bench/motion_speed.py [--tfwarp build/tfwarp] [--frames 100000] [--repeats 5]

CPU = user + sys of the child (wait4), wall = spawn to exit, medians over the repeats; peak
RSS from /usr/bin/time %M. Target: the stretch under 1 s, and parsing/writing BVH at
least as fast as the strtod loop reads it.
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report  # noqa: E402

FPS = 30
CYCLE = 32  # frames per gait cycle


def skeleton():
    """60 joints: hips, 3 spine, neck, head, and per side shoulder, arm, forearm, hand with 5
    fingers x 3 phalanges, up-leg, leg, foot, toe, toe end and three roll joints (arm, forearm,
    leg). (name, parent index, offset)."""
    j = [("Hips", -1, (0, 95, 0))]

    def add(name, parent, off):
        j.append((name, parent, off))
        return len(j) - 1

    s1 = add("Spine", 0, (0, 8, 0))
    s2 = add("Spine1", s1, (0, 10, 0))
    s3 = add("Spine2", s2, (0, 10, 0))
    neck = add("Neck", s3, (0, 15, 0))
    add("Head", neck, (0, 10, 0))
    for side, sx in (("Left", 1), ("Right", -1)):
        sh = add(side + "Shoulder", s3, (4 * sx, 12, 0))
        arm = add(side + "Arm", sh, (14 * sx, 0, 0))
        fore = add(side + "ForeArm", arm, (0, -28, 0))
        hand = add(side + "Hand", fore, (0, -25, 0))
        for f in range(5):
            p = hand
            for k in range(3):
                p = add("%sFinger%d%d" % (side, f, k), p, ((f - 2) * 1.5 * sx, -3.0 if k else -8.0, 0))
        up = add(side + "UpLeg", 0, (9 * sx, -5, 0))
        leg = add(side + "Leg", up, (0, -42, 0))
        foot = add(side + "Foot", leg, (0, -42, 0))
        toe = add(side + "ToeBase", foot, (0, -6, 12))
        add(side + "ToeEnd", toe, (0, 0, 5))
        add(side + "ArmRoll", arm, (0, -10, 0))
        add(side + "ForeArmRoll", fore, (0, -10, 0))
        add(side + "LegRoll", leg, (0, -20, 0))
    assert len(j) == 60, len(j)
    return j


def write_bvh(path, frames, seed=5):
    joints = skeleton()
    kids = {i: [k for k, jj in enumerate(joints) if jj[1] == i] for i in range(len(joints))}
    lines = []

    def emit(i, depth):
        name, parent, off = joints[i]
        pad = "\t" * depth
        lines.append("%s%s %s" % (pad, "ROOT" if parent < 0 else "JOINT", name))
        lines.append(pad + "{")
        lines.append("%s\tOFFSET %.2f %.2f %.2f" % (pad, *off))
        lines.append(pad + ("\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"
                            if parent < 0 else "\tCHANNELS 3 Zrotation Xrotation Yrotation"))
        for k in kids[i]:
            emit(k, depth + 1)
        if not kids[i]:
            lines.append(pad + "\tEnd Site")
            lines.append(pad + "\t{")
            lines.append(pad + "\t\tOFFSET 0.00 -3.00 0.00")
            lines.append(pad + "\t}")
        lines.append(pad + "}")

    lines.append("HIERARCHY")
    emit(0, 0)
    lines.append("MOTION")
    lines.append("Frames: %d" % frames)
    lines.append("Frame Time: %.6f" % (1.0 / FPS))
    rng = np.random.default_rng(seed)
    t = np.arange(frames)
    ph = 2 * np.pi * t / CYCLE
    heading = 0.3 * np.sin(2 * np.pi * t / 3000.0)  # slow turns (radians)
    speed_cm = 130.0 / CYCLE
    x = np.cumsum(speed_cm * np.sin(heading))
    z = np.cumsum(speed_cm * np.cos(heading))
    cols = [x, 95 + 2 * np.cos(2 * ph), z, 2 * np.sin(ph), 1.5 * np.sin(2 * ph), np.degrees(heading)]
    for i in range(1, len(joints)):
        amp = rng.uniform(2, 30, 3)
        phase = rng.uniform(0, 2 * np.pi, 3)
        for c in range(3):
            cols.append(amp[c] * np.sin(ph + phase[c]) + 0.2 * amp[c] * np.sin(2 * ph + 2 * phase[c]))
    m = np.stack(cols, axis=1)
    m += rng.normal(0, 0.05, m.shape)  # capture jitter
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
        np.savetxt(f, m, fmt="%.4f", delimiter=" ")
    return len(joints), m.shape[1]


def cpu_of(argv, tmp):
    """(wall, cpu, rss, output) with CPU from wait4 (Popen.communicate reaps, so wait here)."""
    tfile = os.path.join(tmp, "time.txt")
    t0 = time.perf_counter()
    p = subprocess.Popen(["/usr/bin/time", "-f", "%M", "-o", tfile] + argv,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    out = p.stdout.read()
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    with open(tfile) as f:
        rss = int(f.read().split()[-1])
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit("failed: %s\n%s" % (" ".join(argv), out.decode(errors="replace")))
    return wall, ru.ru_utime + ru.ru_stime, rss, out.decode(errors="replace")


def library(build, name):
    """A static library of the build: in its part's folder (av/, libwarp/) or, in older
    layouts, at the top."""
    for sub in ("av", "libwarp", ""):
        path = os.path.join(build, sub, name)
        if os.path.exists(path):
            return path
    return os.path.join(build, name)


def extra_libs(root):
    """What the av library links besides itself: fmt where the text writer uses it."""
    uses_fmt = os.path.exists(os.path.join(root, "av/src/text/number_text.cpp"))
    return (["-lfmt"] if uses_fmt else []) + ["-lpthread"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tfwarp", default="./build/tfwarp")
    ap.add_argument("--frames", type=int, default=100000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--no-write", action="store_true")
    args = ap.parse_args()
    tf = os.path.abspath(args.tfwarp)
    build = os.path.dirname(tf)
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    load0 = os.getloadavg()[0]
    with tempfile.TemporaryDirectory(prefix="tfwarp-motion-speed-") as work:
        big, out = os.path.join(work, "big.bvh"), os.path.join(work, "out.bvh")
        t0 = time.perf_counter()
        joints, channels = write_bvh(big, args.frames)
        made = time.perf_counter() - t0
        mb = os.path.getsize(big) / 1e6
        print("made %s: %d joints, %d channels, %.1f MB in %.1f s" % (big, joints, channels, mb, made),
              file=sys.stderr)
        runs = {"stretch": [], "info": []}
        summary = ""
        for _ in range(args.repeats):
            if os.path.exists(out):
                os.remove(out)
            os.sync()  # no earlier output written back to disk beside the timed run
            w, c, r, text = cpu_of([tf, "stretch", big, out, "--factor", "2"], work)
            runs["stretch"].append((w, c, r))
            summary = text.strip().splitlines()[-1] if text.strip() else ""
            w, c, r, _ = cpu_of([tf, "info", big], work)
            runs["info"].append((w, c, r))
            print("stretch %s info %s" % (runs["stretch"][-1], runs["info"][-1]), file=sys.stderr)
        out_mb = os.path.getsize(out) / 1e6
        # BVH parse / format against a strtod loop, in one process (bench/bvh_parse_speed.cpp).
        parse_text = None
        exe = os.path.join(work, "bvh_parse_speed")
        cc = ["g++", "-O2", "-std=c++17", "-I" + os.path.join(root, "av/include"),
              "-I" + os.path.join(root, "libwarp/include"), "-I/usr/include/eigen3",
              os.path.join(root, "bench/bvh_parse_speed.cpp"),
              library(build, "libav.a"), library(build, "libwarp.a"), "-o", exe] + extra_libs(root)
        p = subprocess.run(cc, capture_output=True, text=True)
        if p.returncode == 0:
            p = subprocess.run([exe, big, str(max(3, args.repeats))], capture_output=True, text=True)
            parse_text = p.stdout.strip()
        else:
            parse_text = "could not build bench/bvh_parse_speed.cpp: " + (p.stderr.strip().splitlines() or ["?"])[-1]
    load1 = os.getloadavg()[0]

    def med(key, i):
        return float(np.median([r[i] for r in runs[key]]))

    rows = []
    for key, label in (("stretch", "`tfwarp stretch big.bvh out.bvh --factor 2`"),
                       ("info", "`tfwarp info big.bvh` (parse + cycle analysis, no write)")):
        rows.append([label, len(runs[key]), "%.3f" % med(key, 1), "%.3f" % med(key, 0),
                     "%.0f" % (max(r[2] for r in runs[key]) / 1024.0)])
    body = [report.header("Motion speed: %d-frame, %d-joint BVH (bench/motion_speed.py)" % (args.frames, joints))]
    body.append("Input: procedural walk made by the script (%d channels, %.1f MB of text, 4 decimals, "
                "slow turns, capture jitter); output %.1f MB. 1-minute load average %.1f before, %.1f "
                "after (nproc %d). Target: the stretch under 1 s.\n"
                % (channels, mb, out_mb, load0, load1, os.cpu_count() or 0))
    body.append(report.table(["command", "runs", "CPU s (median)", "wall s (median)", "peak RSS MiB"], rows))
    if summary:
        body.append("tfwarp's summary line: `%s`\n" % summary.replace("`", "'"))
    if parse_text:
        body.append("bench/bvh_parse_speed.cpp on the same file (best of %d, one process):\n\n```\n%s\n```\n"
                    % (max(3, args.repeats), parse_text))
    text = "\n".join(body)
    print(text)
    if not args.no_write:
        report.write_section("speed_motion", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
