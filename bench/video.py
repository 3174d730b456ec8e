#!/usr/bin/python3
"""Films: fit-to-fill x1.1 of a 3-minute 640x360 25 fps film with stereo 48 kHz audio, tfwarp
against ffmpeg (setpts + atempo) with the same x264 settings, runs alternated; the copy path
(`sync dub.wav out.mp4 --to film.mp4`, against an ffmpeg stream copy + atempo); and peak RSS of
1080p clips of two durations, extrapolated to a 10-minute 1080p film. Writes section 'video' of
bench/RESULTS.md.

  /usr/bin/python3 bench/video.py [--tfwarp build/tfwarp] [--runs 3] [--seconds 180]
                                  [--hd-seconds 10,30,60] [--cache DIR] [--no-write]

The film is tests/film/av_sync.py's flash-and-beep clip (a white flash of 3 frames and a 1 kHz
beep of 0.1 s every second) on lavfi's moving testsrc2 pattern, made once and cached in --cache.
Wall time: this script's clock around the child; CPU = user + sys and peak RSS = %M, both from
/usr/bin/time (the tool alone). Duration error: ffprobe's stream duration minus the exact
target (factor x the input's frame count / fps), for the video and the first audio stream.
A/V offset: each flash's first frame minus its beep's onset, from av_sync.py on the output; the
flashes' drift is their distance from factor x their input times. Targets: wall ratio
tfwarp/ffmpeg <= 1.15, tfwarp peak RSS < 300 MiB, |A/V offset| <= 40 ms (one frame) with a median
under 20 ms.
"""
import argparse
import os
import statistics
import subprocess
import sys
import time

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "tests", "film"))
import av_sync  # noqa: E402
import report  # noqa: E402
import tools as tl  # noqa: E402

FPS = 25
X264 = ["-preset", "veryfast", "-crf", "23"]
TF_X264 = ["--preset", "veryfast", "--crf", "23"]
MIB = 1024.0


def film(cache, seconds, size):
    """The flash-and-beep film of `seconds` at `size`, made once (written beside, then renamed,
    so an interrupted run leaves no half film in the cache)."""
    path = os.path.join(cache, "flash_%s_%dfps_%ds_testsrc2.mp4" % (size, FPS, seconds))
    if not os.path.exists(path):
        part = path + ".part.mp4"
        av_sync.make(part, seconds, FPS, size=size, background="testsrc2")
        os.replace(part, path)
    return path


def probe(path):
    """(video seconds, video packets, first audio stream's seconds) from ffprobe."""
    out = subprocess.run(["ffprobe", "-v", "error", "-count_packets", "-show_entries",
                          "stream=codec_type,duration,nb_read_packets", "-of", "csv=p=0", path],
                         capture_output=True, text=True, check=True).stdout
    video = audio = None
    for line in out.splitlines():
        kind, dur, packets = (line.split(",") + ["", ""])[:3]
        if kind == "video" and video is None:
            video = (float(dur), int(packets))
        elif kind == "audio" and audio is None:
            audio = float(dur)
    return video[0], video[1], audio


def load():
    with open("/proc/loadavg") as f:
        return float(f.read().split()[0])


def timed(argv, out, work, loads):
    """One run of argv writing `out`: dict of wall, cpu (s), rss (MiB); raises if it fails."""
    if os.path.exists(out):
        os.remove(out)
    loads.append(load())
    ok, wall, rss, cpu, err = tl.run_timed(argv, work)
    loads.append(load())
    if not ok or not os.path.exists(out):
        raise RuntimeError("%s failed: %s" % (argv[0], err))
    return {"wall": wall, "cpu": cpu, "rss": rss / MIB}


def alternate(commands, runs, work, loads):
    """Run each (name, argv, out) in turn, `runs` rounds, so load changes hit every tool alike.
    Returns {name: [run dicts]}."""
    res = {name: [] for name, _, _ in commands}
    for k in range(runs):
        for name, argv, out in commands:
            r = timed(argv, out, work, loads)
            res[name].append(r)
            print("run %d %-8s wall %6.1f s  cpu %6.1f s  rss %6.1f MiB  (load %.1f)"
                  % (k + 1, name, r["wall"], r["cpu"], r["rss"], loads[-1]), flush=True)
    return res


def sync_quality(out, in_flashes, factor):
    """A/V offsets and flash drift of `out` (ms)."""
    m = av_sync.measure(out)
    off = [abs(o) for o in m["offsets_ms"]]
    drift = [abs(1000.0 * (f - factor * t)) for f, t in zip(m["flashes"], in_flashes)]
    return {"flashes": len(m["flashes"]), "beeps": len(m["beeps"]),
            "median": statistics.median(off) if off else float("nan"),
            "max": max(off) if off else float("nan"),
            "drift": max(drift) if drift else float("nan")}


def durations(out, target_seconds):
    v, packets, a = probe(out)
    return {"video_err": 1000.0 * (v - target_seconds), "audio_err": 1000.0 * (a - target_seconds),
            "frames": packets}


def summary(runs):
    med = {k: statistics.median(r[k] for r in runs) for k in ("wall", "cpu", "rss")}
    med["walls"] = [r["wall"] for r in runs]
    return med


def fit_commands(tf, inp, work, factor):
    return [
        ("tfwarp", [tf, "stretch", inp, os.path.join(work, "fit_tfwarp.mp4"), "--factor",
                    "%g" % factor] + TF_X264, os.path.join(work, "fit_tfwarp.mp4")),
        ("ffmpeg", ["ffmpeg", "-nostdin", "-v", "error", "-y", "-i", inp, "-filter_complex",
                    "[0:v]setpts=%g*PTS[v];[0:a]atempo=1/%g[a]" % (factor, factor),
                    "-map", "[v]", "-map", "[a]", "-c:v", "libx264"] + X264 +
         ["-c:a", "aac", os.path.join(work, "fit_ffmpeg.mp4")], os.path.join(work, "fit_ffmpeg.mp4")),
    ]


def video_hashes(path):
    """The video packets' framemd5 lines, split into (size, hash) pairs and whole lines."""
    out = subprocess.run(["ffmpeg", "-nostdin", "-v", "error", "-i", path, "-map", "0:v", "-c", "copy",
                          "-f", "framemd5", "-"], capture_output=True, text=True, check=True).stdout
    lines = [ln for ln in out.splitlines() if ln and not ln.startswith("#")]
    return [tuple(c.strip() for c in ln.split(",")[4:6]) for ln in lines], lines


def copy_path(tf, inp, work, runs, loads, dub_factor):
    dub = os.path.join(work, "dub.wav")
    timed([tf, "stretch", inp, dub, "--factor", "%g" % dub_factor], dub, work, [])
    outs = {"tfwarp": os.path.join(work, "copy_tfwarp.mp4"), "ffmpeg": os.path.join(work, "copy_ffmpeg.mp4")}
    cmds = [
        ("tfwarp", [tf, "sync", dub, outs["tfwarp"], "--to", inp], outs["tfwarp"]),
        ("ffmpeg", ["ffmpeg", "-nostdin", "-v", "error", "-y", "-i", inp, "-i", dub, "-filter_complex",
                    "[1:a]atempo=%g[a]" % dub_factor, "-map", "0:v", "-map", "[a]", "-c:v", "copy",
                    "-c:a", "aac", "-shortest", outs["ffmpeg"]], outs["ffmpeg"]),
    ]
    res = alternate(cmds, runs, work, loads)
    ref_pairs, ref_lines = video_hashes(inp)
    checks = {}
    for name, out in outs.items():
        pairs, lines = video_hashes(out)
        checks[name] = {"packets": len(pairs), "same_hashes": pairs == ref_pairs,
                        "same_lines": lines == ref_lines}
    return res, checks, len(ref_pairs)


def rss_scaling(tf, cache, work, hd_seconds, factor, loads):
    """tfwarp's fit x`factor` on 1920x1080 clips of each duration: [(seconds, run dict)]."""
    points = []
    for s in hd_seconds:
        inp = film(cache, s, "1920x1080")
        out = os.path.join(work, "hd_%ds.mp4" % s)
        r = timed([tf, "stretch", inp, out, "--factor", "%g" % factor] + TF_X264, out, work, loads)
        q = sync_quality(out, av_sync.flashes(inp), factor)
        print("1080p %d s: wall %.1f s, rss %.1f MiB, A/V median %.1f ms max %.1f ms"
              % (s, r["wall"], r["rss"], q["median"], q["max"]), flush=True)
        points.append((s, r, q))
    return points


def line_fit(xs, ys):
    """Least-squares intercept and slope."""
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx else 0.0
    return my - slope * mx, slope


def paired_ratios(tf, ff):
    """tfwarp's wall over ffmpeg's, round by round (the two runs of a round are adjacent)."""
    return [t / f for t, f in zip(tf["walls"], ff["walls"])]


def fmt_walls(w):
    return ", ".join("%.1f" % x for x in w)


def body_text(a, fit, qual, dur, copy, checks, copy_qual, ref_packets, hd, loads, elapsed):
    tf, ff = fit["tfwarp"], fit["ffmpeg"]
    out = [report.header("Films: fit-to-fill, copy path, memory (bench/video.py)")]
    out.append("Film: %d s, 640x360 %d fps (libx264 veryfast, lavfi testsrc2 with luma x0.6, a white "
               "flash of 3 frames every second), stereo 48 kHz AAC with a 1 kHz beep of 0.1 s at each "
               "flash (tests/film/av_sync.py). Fit-to-fill x%g, %d alternated runs per tool; medians "
               "shown. Load average (1 min) seen during the timed runs: %.1f to %.1f, median %.1f, on "
               "%d cores, shared with other builds: wall times are noisy, the ratio is the figure. "
               "Full run took %.0f s.\n"
               % (a.seconds, FPS, a.factor, a.runs, min(loads), max(loads), statistics.median(loads),
                  os.cpu_count() or 0, elapsed))
    out.append("tfwarp: `tfwarp stretch film.mp4 out.mp4 --factor %g --preset veryfast --crf 23`. "
               "ffmpeg: `ffmpeg -i film.mp4 -filter_complex \"[0:v]setpts=%g*PTS[v];[0:a]atempo=1/%g[a]\" "
               "-map [v] -map [a] -c:v libx264 -preset veryfast -crf 23 -c:a aac out.mp4`.\n"
               % (a.factor, a.factor, a.factor))
    cols = ["tool", "wall s (runs)", "CPU s", "peak RSS MiB", "frames", "video dur. err ms",
            "audio dur. err ms", "A/V median ms", "A/V max ms", "flash drift max ms", "flashes/beeps"]
    rows = []
    for name in ("tfwarp", "ffmpeg"):
        s, q, d = fit[name], qual[name], dur[name]
        rows.append([name, "%.1f (%s)" % (s["wall"], fmt_walls(s["walls"])), "%.1f" % s["cpu"],
                     "%.0f" % s["rss"], d["frames"], "%+.1f" % d["video_err"], "%+.1f" % d["audio_err"],
                     "%.1f" % q["median"], "%.1f" % q["max"], "%.1f" % q["drift"],
                     "%d/%d" % (q["flashes"], q["beeps"])])
    out.append(report.table(cols, rows))
    wall_ratio, cpu_ratio = tf["wall"] / ff["wall"], tf["cpu"] / ff["cpu"]
    paired = paired_ratios(tf, ff)
    out.append("Ratios tfwarp/ffmpeg: wall **%.2f** (target <= 1.15: %s; the median of each round's "
               "ratio, the two runs next to each other in time: %.2f, from %.2f to %.2f), CPU %.2f, "
               "peak RSS %.2f. tfwarp peak RSS %.0f MiB (target < 300 MiB: %s). Exact target: %d "
               "frames, %.3f s.\n"
               % (wall_ratio, "met" if wall_ratio <= 1.15 else "NOT met", statistics.median(paired),
                  min(paired), max(paired), cpu_ratio, tf["rss"] / ff["rss"], tf["rss"],
                  "met" if tf["rss"] < 300 else "NOT met", a.target_frames, a.target_seconds))
    ct, cf = copy["tfwarp"], copy["ffmpeg"]
    out.append("### Copy path\n\nDub: the film's audio stretched x%g by `tfwarp stretch film.mp4 "
               "dub.wav --factor %g`. tfwarp: `tfwarp sync dub.wav out.mp4 --to film.mp4`; ffmpeg: "
               "`ffmpeg -i film.mp4 -i dub.wav -filter_complex \"[1:a]atempo=%g[a]\" -map 0:v -map [a] "
               "-c:v copy -c:a aac -shortest out.mp4`. Copy check: `ffmpeg -i F -map 0:v -c copy -f "
               "framemd5 -` of the film (%d packets) against the output's.\n"
               % (a.dub_factor, a.dub_factor, a.dub_factor, ref_packets))
    rows = []
    for name, s in (("tfwarp", ct), ("ffmpeg", cf)):
        c, q = checks[name], copy_qual[name]
        rows.append([name, "%.1f (%s)" % (s["wall"], fmt_walls(s["walls"])), "%.1f" % s["cpu"],
                     "%.0f" % s["rss"], c["packets"],
                     "yes" if c["same_hashes"] else "NO", "yes" if c["same_lines"] else "no",
                     "%.1f" % q["median"], "%.1f" % q["max"]])
    out.append(report.table(["tool", "wall s (runs)", "CPU s", "peak RSS MiB", "video packets",
                             "same size+hash", "same framemd5 lines (incl. pts)", "A/V median ms",
                             "A/V max ms"], rows))
    out.append("Ratio tfwarp/ffmpeg on the copy path: wall %.2f (per round: median %.2f), peak RSS %.2f.\n"
               % (ct["wall"] / cf["wall"], statistics.median(paired_ratios(ct, cf)), ct["rss"] / cf["rss"]))
    out.append(hd_text(hd, a, tf["rss"]))
    return "\n".join(out)


def hd_text(hd, a, rss_small):
    """The 1080p rows and the 10-minute estimate. Peak RSS is the larger of two phases: first
    every audio track is decoded and warped whole (the decoded input and the warped output, both
    float, held at once), then the picture is encoded with only the warped output held. At
    640x360 the audio phase is the peak (its fixed part: the fit's RSS less the audio); at 1080p
    the encoding phase is (its fixed part: each clip's RSS less its warped audio)."""
    if not hd:
        return ""
    second = 48000 * 2 * 4 / MIB / MIB  # one second of 48 kHz stereo float, MiB
    audio_rate, video_rate = second * (1 + a.factor), second * a.factor
    audio_fixed = rss_small - audio_rate * a.seconds
    video_fixed = statistics.median(r["rss"] - video_rate * s for s, r, _ in hd)
    minutes = 600
    audio_peak, video_peak = audio_fixed + audio_rate * minutes, video_fixed + video_rate * minutes
    w0, wslope = line_fit([s for s, _, _ in hd], [r["wall"] for _, r, _ in hd])
    rows = [["%d s" % s, "%.1f" % r["wall"], "%.1f" % r["cpu"], "%.0f" % r["rss"],
             "%.0f" % (r["rss"] - video_rate * s), "%.1f / %.1f" % (q["median"], q["max"])]
            for s, r, q in hd]
    table = report.table(["clip", "wall s", "CPU s", "peak RSS MiB", "less the warped audio MiB",
                          "A/V median / max ms"], rows)
    return ("### 1080p: what a 10-minute film needs\n\n`tfwarp stretch` x%g (veryfast, crf 23) of "
            "1920x1080 %d fps clips of the same pattern, one run each:\n\n%s\n"
            "How the estimate is made: tfwarp's peak RSS is the larger of two phases. First every "
            "audio track is decoded and warped whole, the decoded input and the warped output held "
            "at once (48 kHz stereo float: %.2f MiB per second of film at x%g); then the picture is "
            "decoded and encoded frame by frame with only the warped output held (%.2f MiB per "
            "second of film). At 640x360 the audio phase is the peak: %.0f MiB at %d s, %.0f MiB "
            "without its audio. At 1080p the encoding phase is: the clips' RSS less their warped "
            "audio stays flat (median %.0f MiB: decoder, x264's lookahead and reference frames). "
            "A 10-minute 1080p film with stereo audio: audio phase %.0f + %.0f = %.0f MiB, encoding "
            "phase %.0f + %.0f = %.0f MiB, so **about %.0f MiB** peak RSS (each more audio track "
            "adds %.0f MiB). Wall time on this loaded machine, from a line through the clips: about "
            "%.0f s.\n"
            % (a.factor, FPS, table, audio_rate, a.factor, video_rate, rss_small, a.seconds,
               audio_fixed, video_fixed, audio_fixed, audio_rate * minutes, audio_peak, video_fixed,
               video_rate * minutes, video_peak, max(audio_peak, video_peak),
               video_rate * minutes, w0 + wslope * minutes))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tfwarp", default="./build/tfwarp")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--seconds", type=int, default=180)
    ap.add_argument("--factor", type=float, default=1.1)
    ap.add_argument("--dub-factor", type=float, default=1.2)
    ap.add_argument("--hd-seconds", default="10,30,60", help="1080p clip durations, comma-separated ('' skips)")
    ap.add_argument("--cache", default="/tmp/tfwarp-bench-video")
    ap.add_argument("--no-write", action="store_true", help="do not touch RESULTS.md")
    a = ap.parse_args()
    t0 = time.time()
    tf = os.path.abspath(a.tfwarp)
    os.makedirs(a.cache, exist_ok=True)
    work = os.path.join(a.cache, "out")
    os.makedirs(work, exist_ok=True)
    inp = film(a.cache, a.seconds, "640x360")
    _, in_packets, _ = probe(inp)
    a.target_frames = round(a.factor * in_packets)
    a.target_seconds = a.target_frames / FPS
    in_flashes = av_sync.flashes(inp)

    loads = []
    fit = alternate(fit_commands(tf, inp, work, a.factor), a.runs, work, loads)
    qual, dur = {}, {}
    for name, _, out in fit_commands(tf, inp, work, a.factor):
        qual[name] = sync_quality(out, in_flashes, a.factor)
        dur[name] = durations(out, a.target_seconds)
        print(name, qual[name], dur[name], flush=True)
    copy, checks, ref_packets = copy_path(tf, inp, work, a.runs, loads, a.dub_factor)
    copy_qual = {}
    for name in ("tfwarp", "ffmpeg"):
        copy_qual[name] = sync_quality(os.path.join(work, "copy_%s.mp4" % name), in_flashes, 1.0)
        print("copy", name, checks[name], copy_qual[name], flush=True)
    hd = rss_scaling(tf, a.cache, work, [int(s) for s in a.hd_seconds.split(",") if s], a.factor, loads)

    text = body_text(a, {k: summary(v) for k, v in fit.items()}, qual, dur,
                     {k: summary(v) for k, v in copy.items()}, checks, copy_qual, ref_packets, hd, loads,
                     time.time() - t0)
    print(text)
    if not a.no_write:
        report.write_section("video", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
