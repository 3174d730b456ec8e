#!/usr/bin/python3
"""Speed benchmark: whole-process wall time and peak RSS of tfwarp and every peer on a 60 s
stereo 44.1 kHz music-like signal (chords + noise + clicks) at r = 1.25 (output/input), all in
one run. Writes section 'speed' of bench/RESULTS.md.

  /usr/bin/python3 bench/speed.py [--tfwarp build/tfwarp] [--repeats 3]

Wall time: median over --repeats runs of the whole process (spawn to exit), measured with
time.perf_counter around the child; CPU = user + sys seconds of the child (median), less
sensitive than wall time to other load on a shared machine. Peak RSS: /usr/bin/time's %M
(max over the runs). 'x real time' = input duration / median wall time. 'peer / tfwarp' = the peer's
median wall time divided by tfwarp's (> 1: tfwarp faster).
"""
import argparse
import os
import sys
import tempfile
import time

import numpy as np

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report  # noqa: E402
import tools as tl  # noqa: E402
import wavio  # noqa: E402

SR = 44100
SECONDS = 60.0
RATIO = 1.25


def music_like(seconds=SECONDS, seed=3):
    """Stereo: a I-vi-IV-V chord progression (2 s per chord, 3 voices with 6 harmonics, slightly
    different voicing per channel), -30 dB pink-ish noise, and a click every 0.5 s."""
    n = int(round(seconds * SR))
    t = np.arange(n) / SR
    rng = np.random.default_rng(seed)
    chords = [(261.63, 329.63, 392.0), (220.0, 261.63, 329.63),
              (174.61, 220.0, 261.63), (196.0, 246.94, 293.66)]
    out = np.zeros((n, 2))
    seg = int(2 * SR)
    for c in range(0, n, seg):
        fs = chords[(c // seg) % 4]
        tt = t[c:c + seg] - t[c]
        env = np.minimum(1, tt / 0.02) * np.exp(-tt / 1.5)
        for ch in range(2):
            for v, f in enumerate(fs):
                for k in range(1, 7):
                    out[c:c + seg, ch] += (0.05 / k) * env * np.sin(
                        2 * np.pi * f * k * (1 + 0.001 * ch * (v + 1)) * tt + v + ch)
    noise = rng.standard_normal((n, 2))
    noise = noise + 0.9 * np.roll(noise, 1, axis=0)
    out += 0.03 * noise / np.sqrt(np.mean(noise ** 2))
    click = 0.5 * rng.standard_normal(400) * np.exp(-np.arange(400) / 60.0)
    for i in range(int(0.25 * SR), n - 400, int(0.5 * SR)):
        out[i:i + 400] += click[:, None]
    return out / (np.abs(out).max() * 1.1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tfwarp", default="./build/tfwarp")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--no-write", action="store_true")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="tfwarp-speed-") as work:
        x = music_like()
        inp = os.path.join(work, "in.wav")
        wavio.write(inp, SR, x)
        n = len(x)
        m = int(round(RATIO * n))
        results, notes = [], []
        load0 = os.getloadavg()[0]
        for name, build, avail, why in tl.tools(args.tfwarp, with_fixed=False):
            if not avail:
                notes.append("%s: not run (%s)" % (name, why))
                continue
            walls, cpus, rss, good = [], [], 0, True
            for k in range(args.repeats):
                out = os.path.join(work, "out.wav")
                if os.path.exists(out):
                    os.remove(out)
                ok, wall, maxrss, cpu, err = tl.run_timed(build(inp, out, n, m, SR), work)
                if not ok:
                    notes.append("%s failed: %s" % (name, err))
                    good = False
                    break
                walls.append(wall)
                cpus.append(cpu)
                rss = max(rss, maxrss)
            if good:
                results.append((name, float(np.median(walls)), float(np.median(cpus)), rss))
            print(name, walls, cpus, rss, file=sys.stderr)
        load1 = os.getloadavg()[0]
    base = next((r for r in results if r[0] == "tfwarp"), None)
    cols = ["tool", "median wall s", "x real time (wall)", "CPU s (user+sys)", "x real time (CPU)", "peak RSS MiB",
            "peer wall / tfwarp's", "peer CPU / tfwarp's"]
    rows = []
    for name, wall, cpu, rss in results:
        rows.append([name, "%.3f" % wall, "%.0f" % (SECONDS / wall), "%.3f" % cpu,
                     "%.0f" % (SECONDS / cpu) if cpu > 0 else "–",
                     "%.1f" % (rss / 1024.0),
                     "%.1f" % (wall / base[1]) if base else "–",
                     "%.1f" % (cpu / base[2]) if base else "–"])
    body = [report.header("Speed: 60 s stereo 44.1 kHz, r = %g (bench/speed.py)" % RATIO)]
    body.append("Whole process, median of %d runs, one run of every tool on the same machine; "
                "input 32-bit PCM WAV, output as each tool writes it. Definitions: docstring "
                "of bench/speed.py. 1-minute load average: %.1f before, %.1f after "
                "(nproc %d; above nproc the wall times are inflated by other work).\n"
                % (args.repeats, load0, load1, os.cpu_count() or 0))
    body.append(report.table(cols, rows))
    if notes:
        body.append("Notes:\n\n" + "\n".join("- " + s for s in notes) + "\n")
    text = "\n".join(body)
    print(text)
    if not args.no_write:
        report.write_section("speed", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
