#!/usr/bin/python3
"""Batch speed: `tfwarp batch JOBS.csv` of 40 small jobs (30 audio stretches of a 10 s stereo
44.1 kHz file at factors 0.75 .. 1.5, 10 motion stretches of media/walk.bvh) with -j 1 against
-j 2, and the same file split in two with --shard 0/2 + --shard 1/2 (what two machines or two
array tasks would run). Writes section 'speed_batch' of bench/RESULTS.md.

  /usr/bin/python3 bench/batch_speed.py [--tfwarp build/tfwarp] [--repeats 3]

Whole process; wall = spawn to exit (the figure a speedup is about), CPU = user + sys of the
process (wait4); medians over the repeats, interleaved. Speedup = median wall of -j 1 / median
wall of -j 2; on a machine whose load average is above nproc the other work takes the second
core and the speedup shrinks toward 1.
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
import speed  # noqa: E402
import wavio  # noqa: E402


def run(argv, cwd):
    t0 = time.perf_counter()
    p = subprocess.Popen(argv, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    out = p.stdout.read()
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit("failed: %s\n%s" % (" ".join(argv), out.decode(errors="replace")[-2000:]))
    return wall, ru.ru_utime + ru.ru_stime, out.decode(errors="replace")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tfwarp", default="./build/tfwarp")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--no-write", action="store_true")
    args = ap.parse_args()
    tf = os.path.abspath(args.tfwarp)
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    walk = os.path.join(root, "media", "walk.bvh")
    load0 = os.getloadavg()[0]
    with tempfile.TemporaryDirectory(prefix="tfwarp-batch-") as work:
        wavio.write(os.path.join(work, "in.wav"), speed.SR, speed.music_like(10.0))
        lines = ["command,input,output,options"]
        factors = np.linspace(0.75, 1.5, 30)
        for i, f in enumerate(factors):
            lines.append("stretch,in.wav,out/a%02d.wav,--factor %.4f" % (i, f))
        for i in range(10):
            lines.append("stretch,%s,out/m%02d.bvh,--factor %.2f" % (walk, i, 1.2 + 0.2 * i))
        with open(os.path.join(work, "jobs.csv"), "w") as f:
            f.write("\n".join(lines) + "\n")
        variants = [("-j 1", [["-j", "1"]]), ("-j 2", [["-j", "2"]]),
                    ("--shard 0/2 then --shard 1/2 (-j 1 each, one after the other)",
                     [["-j", "1", "--shard", "0/2"], ["-j", "1", "--shard", "1/2"]])]
        times = {v[0]: [] for v in variants}
        for _ in range(args.repeats):
            for name, parts in variants:
                os.makedirs(os.path.join(work, "out"), exist_ok=True)
                for fn in os.listdir(os.path.join(work, "out")):
                    os.remove(os.path.join(work, "out", fn))
                wall = cpu = 0.0
                walls = []
                for extra in parts:
                    w, c, _ = run([tf, "batch", "jobs.csv", "-q"] + extra, work)
                    wall += w
                    cpu += c
                    walls.append(w)
                made = len(os.listdir(os.path.join(work, "out")))
                times[name].append((wall, cpu, made, walls))
                print(name, wall, cpu, made, file=sys.stderr)
    load1 = os.getloadavg()[0]
    rows = []
    j1 = float(np.median([t[0] for t in times["-j 1"]]))
    for name, _ in variants:
        wall = float(np.median([t[0] for t in times[name]]))
        cpu = float(np.median([t[1] for t in times[name]]))
        made = min(t[2] for t in times[name])
        rows.append([name, "%.2f" % wall, "%.2f" % cpu, "%.2f" % (j1 / wall), "%d/40" % made])
    body = [report.header("Batch: 40 small jobs (bench/batch_speed.py)")]
    body.append("30 audio stretches of a 10 s stereo 44.1 kHz file (factors 0.75 .. 1.5) and 10 motion "
                "stretches of media/walk.bvh, one jobs file. Median of %d, interleaved. 1-minute load "
                "average %.1f before, %.1f after (nproc %d: above it the second thread competes with "
                "other work, and the speedup shrinks toward 1).\n"
                % (args.repeats, load0, load1, os.cpu_count() or 0))
    body.append(report.table(["run", "wall s", "CPU s (user+sys)", "speedup vs -j 1 (wall)", "outputs"], rows))
    text = "\n".join(body)
    print(text)
    if not args.no_write:
        report.write_section("speed_batch", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
