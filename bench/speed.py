#!/usr/bin/python3
"""Speed benchmark: whole-process CPU time, wall time and peak RSS of tfwarp and every peer on
the same files, in one run: a 60 s stereo 44.1 kHz music-like signal (chords + noise + clicks)
at r = 0.8 and r = 1.25 (output/input duration), and a 10-minute one at r = 1.25 (growth).
Writes section 'speed' of bench/RESULTS.md.

  /usr/bin/python3 bench/speed.py [--tfwarp build/tfwarp] [--repeats 5] [--long-repeats 5]
                                  [--long-peer-repeats 1] [--only tfwarp,SoundTouch]
                                  [--before other-build/tfwarp]

CPU = user + sys seconds of the child and its children, from wait4's rusage (microsecond
resolution; /usr/bin/time, which wraps the child, adds well under a millisecond). On a shared,
loaded machine CPU time is the figure to compare; wall time (spawn to exit, time.perf_counter)
is inflated by other work whenever the load average exceeds nproc. Peak RSS: /usr/bin/time's %M
(max over the runs; the tool alone, not a fork of this script). Every figure is the median over
the repeats; the repeats are interleaved (run k of every tool before run k+1 of any) so that a
change of load hits all tools alike. 'x real time' = input duration / median time. 'peer /
tfwarp' = the peer's median divided by tfwarp's (> 1: tfwarp faster). Growth = median CPU of the
10-minute file / median CPU of the 60 s file at the same r (target: <= 11 for tfwarp).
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
import tools as tl  # noqa: E402
import wavio  # noqa: E402

SR = 44100
CASES = [("60 s", 60.0, 0.8), ("60 s", 60.0, 1.25), ("10 min", 600.0, 1.25)]


def music_like(seconds=60.0, seed=3, rate=SR):
    """Stereo: a I-vi-IV-V chord progression (2 s per chord, 3 voices with 6 harmonics, slightly
    different voicing per channel), -30 dB pink-ish noise, and a click every 0.5 s."""
    n = int(round(seconds * rate))
    t = np.arange(n) / rate
    rng = np.random.default_rng(seed)
    chords = [(261.63, 329.63, 392.0), (220.0, 261.63, 329.63),
              (174.61, 220.0, 261.63), (196.0, 246.94, 293.66)]
    out = np.zeros((n, 2))
    seg = int(2 * rate)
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
    for i in range(int(0.25 * rate), n - 400, int(0.5 * rate)):
        out[i:i + 400] += click[:, None]
    return out / (np.abs(out).max() * 1.1)


def run_timed(argv, tmpdir):
    """(ok, wall s, CPU s user+sys, peak RSS KiB, stderr tail) of one whole process."""
    tfile = os.path.join(tmpdir, "time.txt")
    t0 = time.perf_counter()
    p = subprocess.Popen(["/usr/bin/time", "-f", "%M", "-o", tfile] + list(argv),
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    err = p.stderr.read()
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    p.stderr.close()
    rss = 0
    try:
        with open(tfile) as f:
            rss = int(f.read().split()[-1])
    except (OSError, IndexError, ValueError):
        pass
    tail = err.decode("utf-8", "replace").strip().splitlines()[-1:] if err else []
    ok = os.waitstatus_to_exitcode(status) == 0
    return ok, wall, ru.ru_utime + ru.ru_stime, rss, (tail[0] if tail else "")


def paired_ratios(results, ci, peer, tool):
    """peer CPU / tool CPU for each round in which both ran (their runs are in round order)."""
    if (ci, peer) not in results or (ci, tool) not in results:
        return []
    a, b = results[(ci, peer)][1], results[(ci, tool)][1]
    if len(a) != len(b):
        return []
    return [x / y for x, y in zip(a, b) if y > 0]


def fmt_ratio(a, b):
    return "%.2f" % (a / b) if b > 0 else "–"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tfwarp", default="./build/tfwarp")
    ap.add_argument("--repeats", type=int, default=5, help="runs per tool on the 60 s files")
    ap.add_argument("--long-repeats", type=int, default=5, help="tfwarp runs on the 10-minute file")
    ap.add_argument("--long-peer-repeats", type=int, default=5, help="peer runs on the 10-minute file")
    ap.add_argument("--before", default="", help="another tfwarp build, run as 'tfwarp (before)' in the same run")
    ap.add_argument("--only", default="", help="comma-separated tool names (default: all)")
    ap.add_argument("--no-write", action="store_true")
    args = ap.parse_args()
    only = [s.strip() for s in args.only.split(",") if s.strip()]
    tf = os.path.abspath(args.tfwarp)
    listed = tl.tools(args.tfwarp, with_fixed=False, with_signalsmith=False)
    # tfwarp warps sections on the cores that the load average leaves idle; the same binary held
    # to one thread and to every core of the CPU set shows what the threads cost in CPU and gain
    # in wall time (every peer here but Rubber Band R2 runs on one thread).
    cores = len(os.sched_getaffinity(0))
    listed.insert(1, ("tfwarp (1 thread)",
                      lambda i, o, n, m, sr: [tf, "stretch", i, o, "--length", str(m), "--threads", "1"],
                      listed[0][2], listed[0][3]))
    if cores > 1:
        listed.insert(2, ("tfwarp (%d threads)" % cores,
                          lambda i, o, n, m, sr: [tf, "stretch", i, o, "--length", str(m), "--threads", str(cores)],
                          listed[0][2], listed[0][3]))
    if args.before:
        before = os.path.abspath(args.before)
        listed.insert(3 if cores > 1 else 2, ("tfwarp (before)",
                          lambda i, o, n, m, sr: [before, "stretch", i, o, "--length", str(m)],
                          os.access(before, os.X_OK), "missing: %s" % args.before))
    all_tools = [t for t in listed if not only or t[0] in only]
    notes, results = [], {}  # results[(case index, tool)] = (walls, cpus, rss)
    started = time.perf_counter()
    load0 = os.getloadavg()[0]
    with tempfile.TemporaryDirectory(prefix="tfwarp-speed-") as work:
        inputs = {}
        for seconds in sorted({c[1] for c in CASES}):
            x = music_like(60.0)
            if seconds > 60:  # the minute repeated with a different gain each time
                reps = int(round(seconds / 60.0))
                x = np.concatenate([x * (0.6 + 0.4 * ((k * 7) % 10) / 10.0) for k in range(reps)])
            path = os.path.join(work, "in%d.wav" % seconds)
            wavio.write(path, SR, x)
            inputs[seconds] = (path, len(x))
        # tfwarp's fixed cost: loading the executable and its shared libraries.
        startup = []
        for _ in range(args.repeats):
            ok, wall, cpu, rss, err = run_timed([tf, "--help"], work)
            if ok:
                startup.append((wall, cpu, rss))
        for ci, (label, seconds, ratio) in enumerate(CASES):
            inp, n = inputs[seconds]
            m = int(round(ratio * n))
            long_case = seconds > 60
            for name, build, avail, why in all_tools:
                if not avail:
                    if ci == 0:
                        notes.append("%s: not run (%s)" % (name, why))
                    continue
                results[(ci, name)] = ([], [], 0)
            reps = max(args.repeats, args.long_repeats, args.long_peer_repeats) if long_case else args.repeats
            for k in range(reps):
                # Each round starts one tool later, so no tool is always the one that runs after
                # the previous round's last (the first run of a round is often the slow one).
                for name, build, avail, why in all_tools[k % len(all_tools):] + all_tools[:k % len(all_tools)]:
                    if (ci, name) not in results:
                        continue
                    if long_case and k >= (args.long_repeats if name.startswith("tfwarp") else args.long_peer_repeats):
                        continue
                    out = os.path.join(work, "out.wav")
                    if os.path.exists(out):
                        os.remove(out)
                    # The previous run's output is written back to disk by the kernel after it
                    # exits; flushed here, untimed, so that it does not run beside the next
                    # tool (the first tool of each round was measured up to 2x slow).
                    os.sync()
                    ok, wall, cpu, rss, err = run_timed(build(inp, out, n, m, SR), work)
                    if not ok:
                        notes.append("%s failed on %s r=%g: %s" % (name, label, ratio, err))
                        del results[(ci, name)]
                        continue
                    walls, cpus, peak = results[(ci, name)]
                    walls.append(wall)
                    cpus.append(cpu)
                    results[(ci, name)] = (walls, cpus, max(peak, rss))
                    print("%s r=%g %s: wall %.3f cpu %.3f rss %d" % (label, ratio, name, wall, cpu, rss),
                          file=sys.stderr)
    load1 = os.getloadavg()[0]
    elapsed = time.perf_counter() - started

    def med(ci, name):
        walls, cpus, rss = results[(ci, name)]
        return float(np.median(walls)), float(np.median(cpus)), rss, len(cpus)

    body = [report.header("Speed: tfwarp and peers, whole process (bench/speed.py)")]
    body.append(
        "Inputs: the music-like stereo signal of bench/speed.py (chords, noise, clicks), 44.1 kHz "
        "32-bit PCM WAV; the 10-minute file is the same minute ten times at different gains. "
        "Output as each tool writes it (exact length, commands in bench/tools.py). CPU = user + sys "
        "of the child (wait4), the primary figure on this shared machine; wall = spawn to exit. "
        "tfwarp warps sections on as many threads as its CPU set (%d cores) has cores that the "
        "1-minute load average leaves idle (1 at a load of 2 or more here); the rows '1 thread' and "
        "'%d threads' are the same binary with --threads. The peers work on one thread (SoundTouch, "
        "sox, ffmpeg, R3: wall = CPU + I/O waits) except Rubber Band R2 (wall below CPU). "
        "Medians over the runs shown; runs interleaved across tools, each round starting one tool later. 1-minute load average %.1f "
        "before, %.1f after (nproc %d: wall times are inflated whenever the load exceeds it). Whole "
        "run took %.0f s.\n" % (cores, cores, load0, load1, os.cpu_count() or 0, elapsed))
    for ci, (label, seconds, ratio) in enumerate(CASES):
        names = [t[0] for t in all_tools if (ci, t[0]) in results]
        if not names:
            continue
        base = med(ci, "tfwarp") if "tfwarp" in names else None
        cols = ["tool", "runs", "CPU s (median)", "x real time (CPU)", "wall s (median)", "peak RSS MiB",
                "peer CPU / tfwarp's", "peer wall / tfwarp's"]
        rows = []
        for name in names:
            wall, cpu, rss, runs = med(ci, name)
            rows.append([name, runs, "%.3f" % cpu, "%.0f" % (seconds / cpu) if cpu > 0 else "–",
                         "%.3f" % wall, "%.1f" % (rss / 1024.0),
                         fmt_ratio(cpu, base[1]) if base else "–", fmt_ratio(wall, base[0]) if base else "–"])
        body.append("### %s stereo 44.1 kHz, r = %g\n" % (label, ratio))
        body.append(report.table(cols, rows))
    # Growth: the long file against the 60 s file at the same ratio.
    short = next((i for i, c in enumerate(CASES) if c[1] == 60.0 and c[2] == 1.25), None)
    longc = next((i for i, c in enumerate(CASES) if c[1] > 60.0), None)
    if short is not None and longc is not None:
        rows = []
        for name, *_ in all_tools:
            if (short, name) in results and (longc, name) in results:
                w0, c0, _, _ = med(short, name)
                w1, c1, _, _ = med(longc, name)
                growth = c1 / c0 if c0 > 0 else float("nan")
                rows.append([name, "%.3f" % c0, "%.3f" % c1, "%.2f" % growth,
                             ("yes" if growth <= 11 else "NO") if name == "tfwarp" else ""])
        body.append("### Growth: 10 min against 60 s (r = 1.25, CPU)\n")
        body.append(report.table(["tool", "60 s CPU s", "10 min CPU s", "ratio (10x the audio)",
                                  "<= 11 (target)"], rows))
    if startup:
        wall = float(np.median([s[0] for s in startup]))
        cpu = float(np.median([s[1] for s in startup]))
        rss = max(s[2] for s in startup)
        body.append("tfwarp's fixed cost, `tfwarp --help` (loading the executable and its shared "
                    "libraries; FFmpeg and cairo are loaded only by the commands that need them): CPU %.3f s, wall %.3f s, peak RSS "
                    "%.1f MiB (median of %d).\n" % (cpu, wall, rss / 1024.0, len(startup)))
    # The speed targets on the 60 s file.
    lines = []
    for ci, (label, seconds, ratio) in enumerate(CASES):
        if seconds != 60.0 or (ci, "tfwarp") not in results:
            continue
        w_tf, c_tf, _, _ = med(ci, "tfwarp")
        one = med(ci, "tfwarp (1 thread)") if (ci, "tfwarp (1 thread)") in results else None
        many = med(ci, "tfwarp (%d threads)" % cores) if (ci, "tfwarp (%d threads)" % cores) in results else None
        for peer, want in (("SoundTouch", 2.0), ("Rubber Band R3", 50.0)):
            if (ci, peer) in results:
                w_p, c_p, _, _ = med(ci, peer)
                got = c_p / c_tf
                line = ("- r = %g: %s CPU / tfwarp CPU = %.2f (target >= %g: %s); wall %.2f"
                        % (ratio, peer, got, want, "met" if got >= want else "NOT met", w_p / w_tf))
                if one:
                    line += "; against tfwarp on 1 thread: CPU %.2f, wall %.2f" % (c_p / one[1], w_p / one[0])
                if many:
                    line += "; on %d threads: CPU %.2f, wall %.2f" % (cores, c_p / many[1], w_p / many[0])
                # The machine's speed drifts from minute to minute; within one round the tools
                # run back to back, so the ratio of each round's two runs drifts much less.
                paired = paired_ratios(results, ci, peer, "tfwarp")
                if paired:
                    line += ("; paired by round: CPU ratio median %.2f (%.2f-%.2f over %d rounds)"
                             % (float(np.median(paired)), min(paired), max(paired), len(paired)))
                lines.append(line)
    if lines:
        body.append("Targets (60 s file, CPU):\n\n" + "\n".join(lines) + "\n")
    if notes:
        body.append("Notes:\n\n" + "\n".join("- " + s for s in notes) + "\n")
    text = "\n".join(body)
    print(text)
    if not args.no_write:
        report.write_section("speed", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
