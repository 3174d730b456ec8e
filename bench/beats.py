#!/usr/bin/python3
"""`sync walk.bvh out.bvh --to music.wav --beats`: mean footfall-to-beat offset before
and after, on media/walk.bvh (30 fps, a step every ~0.53 s) against beat tracks made here:

- click: a 2 kHz click on every beat (sox-like), nothing else;
- drums: a synthetic band: kick (pitch-falling sine) on every beat, snare-like noise on 2 and 4,
  closed hi-hat noise on the off-beats, a sustained two-note pad with vibrato and a bass note
  per bar, and room noise at -40 dB — the beat tracker has to find the kick among the rest.

Tempos near the walk's cadence and away from it; durations that keep the pace (placed by a
pinned map, every frame kept) and ones that need whole cycles added (the cycle path).

Then every shared walk (and media/walk.bvh) on real instruments: bench/beat_music.py's pieces and
bench/music_corpus.py's beat pieces (fluidsynth, FluidR3_GM), with aubio (aubio-tools) as the
reference tracker: tempo, beat F-measure (70 ms) against the scores' true beats, and phase
locking R of the output's footfalls.

Usage: bench/beats.py [--tfwarp build/tfwarp] [--results bench/RESULTS.md] [--no-write]
                      [--real-only | --synthetic-only] [--old-tfwarp OLD --old-label TEXT]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import beat_music  # noqa: E402
import motion  # noqa: E402
import report  # noqa: E402
import wavio  # noqa: E402

SHARED = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "media", "motion")
WALKS = ["bandai1_walk_normal_001.bvh", "bandai1_walk_active_001.bvh", "bandai2_walk_normal_001.bvh",
         "bvhpython_test_freebvh.bvh", "games105_walk_forward.bvh"]
TOLERANCE = 0.07  # MIREX beat F-measure window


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


def aubio_beats(wav):
    """aubiotrack's beat times (the reference tracker) and `aubio tempo`'s BPM."""
    track = subprocess.run(["aubiotrack", "-i", wav], check=True, capture_output=True, text=True).stdout
    tempo = subprocess.run(["aubio", "tempo", wav], check=True, capture_output=True, text=True).stdout
    return [float(v) for v in track.split()], float(tempo.split()[0])


def f_measure(est, ref, tol=TOLERANCE):
    """MIREX beat F-measure: each reference beat matched at most once within +-tol."""
    if not est or not ref:
        return 0.0
    used, hits = set(), 0
    for t in est:
        best = None
        for k, r in enumerate(ref):
            if k not in used and abs(r - t) <= tol and (best is None or abs(r - t) < abs(ref[best] - t)):
                best = k
        if best is not None:
            used.add(best)
            hits += 1
    p, r = hits / len(est), hits / len(ref)
    return 0.0 if hits == 0 else 2 * p * r / (p + r)


def phase_locking(times, beats, subdivide=False):
    """R = |mean exp(2 pi i phase)|, phase of each time within its beat interval (the half-beat
    interval with subdivide); times outside the beats do not count. NaN when none do."""
    grid = sorted(beats + ([0.5 * (a + b) for a, b in zip(beats, beats[1:])] if subdivide else []))
    z = []
    for t in times:
        k = np.searchsorted(grid, t, side="right") - 1
        if 0 <= k < len(grid) - 1:
            z.append(np.exp(2j * np.pi * (t - grid[k]) / (grid[k + 1] - grid[k])))
    return float(abs(np.mean(z))) if z else float("nan")


def mean_offset(times, beats, subdivide=False):
    """Mean |t - nearest beat| (s) over the times inside the beat grid, as tfwarp reports it."""
    grid = np.array(sorted(beats + ([0.5 * (a + b) for a, b in zip(beats, beats[1:])] if subdivide else [])))
    d = [np.min(np.abs(grid - t)) for t in times if grid[0] - 0.25 <= t <= grid[-1] + 0.25]
    return float(np.mean(d)) if d else float("nan")


def sync_case(tfwarp, walk, wav, tmp):
    out, rep = os.path.join(tmp, "out.bvh"), os.path.join(tmp, "r.json")
    p = subprocess.run([tfwarp, "sync", walk, out, "--to", wav, "--beats", "--report", rep],
                       capture_output=True, text=True)
    if p.returncode != 0:
        return {"error": p.stderr.strip().replace("tfwarp: error: ", "")}
    j = json.load(open(rep))
    j["stderr"] = p.stderr.strip()
    # Seams: the largest angular-velocity jump of the output against the input's largest.
    _, jump_in = motion.frame_stats(motion.rotations(motion.parse_bvh(walk)))
    _, jump_out = motion.frame_stats(motion.rotations(motion.parse_bvh(out)))
    j["seam_ratio"] = float(jump_out.max() / jump_in.max())
    # A change of pace p scales every frame-to-frame velocity change by 1/p^2, so the input played
    # at the output's fastest local pace bounds what a seamless output shows: the baseline.
    pts = [(0.0, 0.0)] + [tuple(a) for a in j["anchors"]] + [(j["input_seconds"], j["output_seconds"])]
    rates = [(b[1] - a[1]) / (b[0] - a[0]) for a, b in zip(pts, pts[1:]) if b[0] > a[0] and b[1] > a[1]]
    fastest = min(rates) if rates else j["pace"]
    j["seam_ratio_paced"] = float(jump_out.max() / (jump_in.max() / fastest ** 2))
    return j


EXCERPT = 18.0  # seconds of a corpus piece: every Bandai walk can be fitted to it (factor <= 4)
SHORT = 10.0


def music_cases(tmp):
    """(name, wav, true beat times, seconds): bench/beat_music.py's pieces, then the first
    EXCERPT seconds of bench/music_corpus.py's beat pieces (built in $TFWARP_CORPUS or
    bench/out/corpus, outside the repo)."""
    cuts = []
    for piece in beat_music.pieces():
        wav, truth, seconds = beat_music.render(piece, tmp)
        cuts.append((piece.name, wav, truth))
        yield piece.name, wav, truth, seconds
    for name, wav, truth in cuts:  # 10 s excerpts: a walk of 5-9 s needs few or no whole cycles
        rate, x = wavio.read(wav)
        short = wav.replace(".wav", "_10s.wav")
        wavio.write(short, rate, x[:int(SHORT * rate), 0])
        yield name + ", first 10 s", short, [t for t in truth if t < SHORT], SHORT
    import music_corpus
    folder, _ = music_corpus.ensure()
    truth = json.load(open(os.path.join(folder, "beats.json")))["pieces"]
    for e in music_corpus.entries("beat"):
        rate, x = wavio.read(e["path"])
        wav = os.path.join(tmp, "excerpt_" + e["file"])
        wavio.write(wav, rate, x[:int(EXCERPT * rate)].mean(axis=1))
        beats = [t for t in truth[e["file"]]["beats"] if t < EXCERPT]
        yield "corpus " + e["file"].replace(".wav", ""), wav, beats, min(EXCERPT, len(x) / rate)


def real_music(tfwarp, tmp):
    """Every shared walk (and media/walk.bvh) on every beat-test piece; the tracker against
    aubio's and the score's beats."""
    here = os.path.dirname(os.path.abspath(__file__))
    walks = [os.path.join(SHARED, w) for w in WALKS] + [os.path.join(here, "..", "media", "walk.bvh")]
    tracker, placed = [], []
    for name, wav, truth, seconds in music_cases(tmp):
        ab, abpm = aubio_beats(wav)
        ours = None
        for walk in walks:
            j = sync_case(tfwarp, walk, wav, tmp)
            row = {"piece": name, "walk": os.path.basename(walk), "seconds": seconds}
            if "error" in j:
                row["error"] = j["error"]
            else:
                ours = ours or j
                sub = j["placed"] and j["steps_per_anchor"] == 2
                fit = [t * j["reference_seconds"] / j["input_seconds"] for t in j["footfalls_in"]]
                row.update({"placed": j["placed"], "why": j.get("not_placed_because", ""),
                            "pairing": f"{j['steps_per_anchor']}:{j['beats_per_anchor']}", "pace": j["pace"],
                            "R": phase_locking(j["footfalls_out"], j["beats"], sub),
                            "R_fit": phase_locking(fit, j["beats"], sub),
                            "R_aubio": phase_locking(j["footfalls_out"], ab, sub),
                            "offset_ms": j["mean_offset_ms"]["output"],
                            "offset_aubio_ms": 1000 * mean_offset(j["footfalls_out"], ab, sub),
                            "frames_exact": abs(j["duration_error_frames"]) < 0.5 + 1e-9,
                            "seam_ratio": j["seam_ratio"], "seam_ratio_paced": j["seam_ratio_paced"],
                            "footfalls": len(j["footfalls_out"]),
                            "warned": [w for w in j.get("warnings", []) if "footfalls not placed" not in w]})
            placed.append(row)
            print(json.dumps(row), flush=True)
        beats = ours["beats"] if ours else []
        tracker.append({"piece": name, "seconds": seconds, "true_bpm": 60 * (len(truth) - 1) / (truth[-1] - truth[0]),
                        "bpm": ours["bpm"] if ours else float("nan"), "aubio_bpm": abpm,
                        "F_truth": f_measure(beats, truth), "F_aubio_truth": f_measure(ab, truth),
                        "F_vs_aubio": f_measure(beats, ab)})
        print(json.dumps(tracker[-1]), flush=True)
    return tracker, placed


def real_lines(tracker, placed):
    lines = ["### Real instruments: every shared walk on every piece", "",
             "Pieces from `bench/beat_music.py`: scores written there, rendered by fluidsynth with",
             "FluidR3_GM (sampled drum kit, bass, piano/guitar/organ, strings), mono 44.1 kHz, cut where the",
             "score ends, and their first 10 s; then `corpus` pieces: the first 18 s of",
             "`bench/music_corpus.py`'s beat pieces",
             "(its own scores and instruments). No speech. Each score's tempo map gives the true beats.",
             "The short walks (bvhpython 2.3 s, games105 1 s) need factors beyond 4; motion takes any factor.",
             "aubio (`aubiotrack`,",
             "`aubio tempo`, Debian's aubio-tools) is the reference tracker. F: MIREX beat F-measure within",
             "70 ms (no beats skipped at the start).", "",
             "| piece | s | true BPM (mean) | tfwarp BPM | aubio BPM | F tfwarp vs truth | F aubio vs truth |"
             " F tfwarp vs aubio |", "|---|---|---|---|---|---|---|---|"]
    for t in tracker:
        lines.append(f"| {t['piece']} | {t['seconds']:.1f} | {t['true_bpm']:.1f} | {t['bpm']:.1f} | "
                     f"{t['aubio_bpm']:.1f} | {t['F_truth']:.2f} | {t['F_aubio_truth']:.2f} | "
                     f"{t['F_vs_aubio']:.2f} |")
    lines += ["", "Footfalls (found again by tfwarp's detector in the output file) against tfwarp's beats:",
              "R = |mean e^{2 pi i phase}| of each footfall's phase within its beat interval (half-beat",
              "interval for two steps a beat), for the output and for a plain duration fit (every footfall",
              "time scaled by the duration ratio); the mean footfall-to-beat offset as `sync` reports it;",
              "R and offset against aubio's beats beside. Pairing: steps:beats per anchor. Seams: the",
              "output's largest angular-velocity jump (RMS over joints, frame to frame) over the input's",
              "largest (stretch's rule: <= 1.3), raw and against the input played at the output's fastest",
              "local pace p between anchors (the input's largest jump / p^2: a walk sped up 1.3x has 1.69x",
              "its jumps without any seam, one slowed down keeps them only where it is not slowed).", "",
              "| walk | piece | placed (pairing, pace) | R | R plain fit | offset ms | R, aubio's beats |"
              " offset ms, aubio's | seams raw / at pace | frames exact |", "|---|---|---|---|---|---|---|---|---|---|"]
    refused = {}
    for r in placed:
        w = r["walk"].replace(".bvh", "")
        if "error" in r:
            why = "the factor is outside sync's 0.25 .. 4" if "outside the supported" in r["error"] else r["error"]
            refused.setdefault((w, why), []).append(r["piece"])
            continue
        how = f"yes ({r['pairing']}, x{r['pace']:.2f})" if r["placed"] else "no: " + r["why"]
        if r.get("warned"):
            how += "; warned: " + "; ".join(w.split(": ", 1)[-1].split(":")[0] for w in r["warned"])
        lines.append(f"| {w} | {r['piece']} | {how} | **{r['R']:.2f}** | {r['R_fit']:.2f} | "
                     f"**{r['offset_ms']:.0f}** | {r['R_aubio']:.2f} | {r['offset_aubio_ms']:.0f} | "
                     f"{r['seam_ratio']:.2f} / {r['seam_ratio_paced']:.2f} | {'yes' if r['frames_exact'] else 'NO'} |")
    ok = [r for r in placed if "error" not in r]
    good = [r for r in ok if r["R"] >= 0.85 and r["offset_ms"] <= 40]
    lines += ["", f"{len(good)} of {len(ok)} runs reach R >= 0.85 and a mean offset <= 40 ms "
              f"(R >= 0.85: {sum(r['R'] >= 0.85 for r in ok)}; offset <= 40 ms: "
              f"{sum(r['offset_ms'] <= 40 for r in ok)}); {len(placed) - len(ok)} refused:"]
    lines += [f"- {w} on {len(p)} pieces: {why}" for (w, why), p in refused.items()]
    warned = [r for r in ok if r.get("warned")]
    if warned:
        lines += ["", f"{len(warned)} runs placed with a warning that the walk cannot be placed well "
                  f"(too few footfalls, or uneven steps); {sum(r in good for r in warned)} of them reach the target. "
                  f"Without them: {sum(r not in warned for r in good)} of {len(ok) - len(warned)}."]
    seams = [r["seam_ratio"] for r in ok]
    paced = [r["seam_ratio_paced"] for r in ok]
    lines += ["", f"Seams: {sum(v <= 1.3 for v in paced)} of {len(paced)} outputs within 1.3x the largest jump "
              f"of the input at the output's fastest pace (largest {max(paced):.2f}); raw, against the input's own: "
              f"{sum(v <= 1.3 for v in seams)} of {len(seams)} (largest {max(seams):.2f})." if seams else ""]
    lines += ["", "Contact sheet: `bench/beats_contact_sheet.png` (1100x440), bandai1_walk_normal_001 on",
              "`funk 140 -> 116`, the input above and `sync --beats`'s output below, made by",
              "`tfwarp sync W.bvh out.bvh --to funk.wav --beats` then",
              "`tfwarp plot W.bvh out.bvh --what beats --soundtrack funk.wav --size 1100x440 --png sheet.png`.", ""]
    return lines


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser()
    ap.add_argument("--tfwarp", default=os.path.join(here, "..", "build", "tfwarp"))
    ap.add_argument("--results", default=os.path.join(here, "RESULTS.md"))
    ap.add_argument("--old-tfwarp", help="an earlier build, its output offset shown beside")
    ap.add_argument("--old-label", default="earlier build")
    ap.add_argument("--old-note", default="", help="what the earlier build did differently")
    ap.add_argument("--no-write", action="store_true")
    ap.add_argument("--real-only", action="store_true", help="only the real-instrument pieces (printed)")
    ap.add_argument("--synthetic-only", action="store_true", help="only the click and drum tracks")
    a = ap.parse_args()
    if a.real_only:
        with tempfile.TemporaryDirectory() as tmp:
            print("\n".join(real_lines(*real_music(os.path.abspath(a.tfwarp), tmp))))
        return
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
        lines += [f"`after, {a.old_label}`: the same run with {a.old_label}"
                  + (f" ({a.old_note})." if a.old_note else "."), ""]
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
    if not a.synthetic_only:
        with tempfile.TemporaryDirectory() as tmp:
            lines += [""] + real_lines(*real_music(os.path.abspath(a.tfwarp), tmp))
    text = "\n".join(lines)
    print(text)
    if not a.no_write:
        report.write_section("beats", text, a.results)


if __name__ == "__main__":
    main()
