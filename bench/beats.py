#!/usr/bin/python3
"""`sync walk.bvh out.bvh --to music.wav --beats`: mean footfall-to-beat offset before
and after, on media/walk.bvh (30 fps, a step every ~0.53 s) against beat tracks made here:

- click: a 2 kHz click on every beat (sox-like), nothing else;
- drums: a synthetic band: kick (pitch-falling sine) on every beat, snare-like noise on 2 and 4,
  closed hi-hat noise on the off-beats, a sustained two-note pad with vibrato and a bass note
  per bar, and room noise at -40 dB — the beat tracker has to find the kick among the rest.

Tempos near the walk's cadence and away from it; durations that keep the pace (placed by a
pinned map, every frame kept) and ones that need whole cycles added (the cycle path).

Usage: bench/beats.py [--tfwarp build/tfwarp] [--results bench/RESULTS.md] [--no-write]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report  # noqa: E402
import wavio  # noqa: E402


def click_track(bpm, seconds, start=0.2, rate=44100):
    x = np.zeros(int(seconds * rate))
    n = int(0.02 * rate)
    k = np.arange(n)
    click = 0.8 * np.sin(2 * np.pi * 2000 * k / rate) * np.exp(-k / (0.004 * rate))
    t = start
    while t + 0.02 < seconds:
        i = int(round(t * rate))
        x[i:i + n] += click
        t += 60.0 / bpm
    return x


def drum_track(bpm, seconds, start=0.2, rate=44100, seed=5):
    rng = np.random.default_rng(seed)
    x = np.zeros(int(seconds * rate))
    beat = 60.0 / bpm

    def add(t, sig):
        i = int(round(t * rate))
        if i >= len(x):
            return
        m = min(len(sig), len(x) - i)
        x[i:i + m] += sig[:m]

    k = np.arange(int(0.25 * rate)) / rate
    kick = 0.9 * np.sin(2 * np.pi * (45 * k + 60 * 0.03 * (1 - np.exp(-k / 0.03)))) * np.exp(-k / 0.08)
    kn = np.arange(int(0.15 * rate)) / rate
    snare = 0.35 * rng.standard_normal(len(kn)) * np.exp(-kn / 0.04) + 0.2 * np.sin(2 * np.pi * 190 * kn) * np.exp(-kn / 0.03)
    hn = np.arange(int(0.05 * rate)) / rate
    hat = np.diff(np.concatenate([[0], rng.standard_normal(len(hn))])) * 0.12 * np.exp(-hn / 0.012)
    n = 0
    t = start
    while t < seconds:
        add(t, kick)
        if n % 2 == 1:
            add(t, snare)
        add(t + 0.5 * beat, hat)
        n += 1
        t += beat
    tt = np.arange(len(x)) / rate
    vib = 1 + 0.004 * np.sin(2 * np.pi * 5 * tt)
    pad = 0.08 * (np.sin(2 * np.pi * 220 * vib * tt) + np.sin(2 * np.pi * 277.2 * vib * tt))
    bar = (np.floor((tt - start) / (4 * beat)).astype(int)) % 4
    bass = 0.12 * np.sin(2 * np.pi * np.array([55.0, 41.2, 49.0, 36.7])[bar] * tt)
    x = x + pad + bass + 0.01 * rng.standard_normal(len(x))
    return 0.9 * x / np.max(np.abs(x))


def run_case(tfwarp, walk, tmp, kind, bpm, seconds):
    wav = os.path.join(tmp, f"{kind}_{bpm}_{seconds}.wav")
    x = click_track(bpm, seconds) if kind == "click" else drum_track(bpm, seconds)
    wavio.write(wav, 44100, x)
    out = os.path.join(tmp, "out.bvh")
    rep = os.path.join(tmp, "r.json")
    cmd = [tfwarp, "sync", walk, out, "--to", wav, "--beats", "--report", rep]
    subprocess.run(cmd, check=True, capture_output=True)
    j = json.load(open(rep))
    m = j["mean_offset_ms"]
    return {"kind": kind, "bpm": bpm, "seconds": seconds, "found_bpm": j["bpm"], "placed": j["placed"],
            "whole_cycles": j["whole_cycles"], "cycle_frames_added": j.get("cycle_frames_added", 0),
            "anchors": len(j["anchors"]), "footfalls_out": len(j["footfalls_out"]),
            "before": m["input_as_is"], "fit_only": m["duration_fit_only"], "after": m["output"],
            "frames": j["output_frames"], "frames_expected": int(round(seconds * 30))}


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser()
    ap.add_argument("--tfwarp", default=os.path.join(here, "..", "build", "tfwarp"))
    ap.add_argument("--results", default=os.path.join(here, "RESULTS.md"))
    ap.add_argument("--old-tfwarp", help="an earlier build, its output offset shown beside")
    ap.add_argument("--old-label", default="earlier build")
    ap.add_argument("--no-write", action="store_true")
    a = ap.parse_args()
    walk = os.path.join(here, "..", "media", "walk.bvh")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for kind in ["click", "drums"]:
            for bpm, seconds in [(120, 6), (104, 6), (120, 12), (112, 12), (100, 12), (126, 15)]:
                rows.append(run_case(os.path.abspath(a.tfwarp), walk, tmp, kind, bpm, seconds))
                if a.old_tfwarp:
                    o = run_case(os.path.abspath(a.old_tfwarp), walk, tmp, kind, bpm, seconds)
                    rows[-1]["old_after"] = o["after"]
                    rows[-1]["old_bpm"] = o["found_bpm"]
                print(json.dumps(rows[-1]), flush=True)

    def f(v):
        return "-" if v is None else f"{v:.0f}"
    lines = [
        "## Motion to a soundtrack (`tfwarp sync walk.bvh out.bvh --to music.wav --beats`)",
        "",
        "`bench/beats.py` (run: `/usr/bin/python3 bench/beats.py --tfwarp build/tfwarp`). media/walk.bvh",
        "(5.73 s, 30 fps, a footfall every ~0.53 s, i.e. ~113 steps/min) against beat tracks the script",
        "makes: `click` (a click per beat) and `drums` (kick per beat, snare on 2 and 4, off-beat hi-hat,",
        "pad with vibrato, bass per bar, noise). Mean |footfall - nearest beat| (ms) over footfalls within",
        "the beats: the input as is, a plain duration fit (every time scaled), and tfwarp's output",
        "(footfalls found again in the output file). 6 s tracks keep the pace (pinned map, every frame",
        "kept); 12-15 s tracks need whole cycles added first (the stretcher), then the pinned map.",
        "",
    ]
    old = bool(a.old_tfwarp)
    if old:
        lines += [f"`after, {a.old_label}`: the same run with {a.old_label} (the cycle path paced the walk",
                  "first, then stretched it by whole cycles to the length, which spread the remainder over the",
                  "jumps and moved later footfalls off their beats again; and the tempo of a pattern repeating",
                  "every two beats was taken at half its rate, now each lag is scored with half its double's).", ""]
    lines += [
        "| track | BPM (found) | s | path | anchored / footfalls out | before | plain fit | "
        + (f"after, {a.old_label} | " if old else "") + "after | frames (exact) |",
        "|---|---|---|---|---|---|---|---|---|" + ("---|" if old else ""),
    ]
    for r in rows:
        path = ("cycles +" + str(r["cycle_frames_added"]) + " fr" if r["whole_cycles"] else "pinned map") + \
            ("" if r["placed"] else ", not placed")
        found = f"{r['found_bpm']:.1f}"
        if "old_bpm" in r and abs(r["old_bpm"] - r["found_bpm"]) > 0.5:
            found += f"; earlier {r['old_bpm']:.1f}"
        lines.append(f"| {r['kind']} | {r['bpm']} ({found}) | {r['seconds']} | {path} | "
                     f"{r['anchors']} / {r['footfalls_out']} | {f(r['before'])} | {f(r['fit_only'])} | "
                     + (f"{f(r.get('old_after'))} | " if old else "") + f"**{f(r['after'])}** | "
                     f"{r['frames']} ({'yes' if r['frames'] == r['frames_expected'] else 'NO'}) |")
    text = "\n".join(lines)
    print(text)
    if not a.no_write:
        report.write_section("beats", text, a.results)


if __name__ == "__main__":
    main()
