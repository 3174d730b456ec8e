#!/usr/bin/python3
"""Dub-to-guide alignment benchmark (issue 5, design §7, §9).

1. Known warp: real speech (the ALSA test voices joined, plus espeak-ng sentences) is warped by a
   smoothly varying time map with a peer tool (rubberband --timemap, so tfwarp is not graded
   against itself), then pink noise (20 dB SNR) and a different EQ are added. That "dub" is aligned
   back to the original with `tfwarp align`, and OUT is compared with GUIDE by windowed
   cross-correlation of their loudness envelopes (400 ms windows, 100 ms hop, windows with speech
   only): median, 95th percentile and worst absolute lag. The map tfwarp wrote is also checked
   against the known one (map error over speech).
2. Two voices: the same words by two espeak-ng voices at different speeds, each word synthesised
   on its own and joined with different pauses, so every word onset is known in both takes; the
   error is |map(dub onset) - guide onset| per word.
3. Speed: a 60 s dub, whole `tfwarp align` run (read, features, DTW, warp, write).

Usage: bench/align.py [--tfwarp build/tfwarp] [--results bench/RESULTS.md]
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy.signal

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import wavio  # noqa: E402

SENTENCES = [
    "The quick brown fox jumps over the lazy dog.",
    "Every morning the baker opens his shop before the sun comes up.",
    "Please remember to close the window when you leave the office.",
    "A small boat drifted slowly across the quiet lake at dusk.",
    "Nobody knew where the old map had been hidden all those years.",
    "She counted the coins twice, then put them back in the jar.",
    "Thunder rolled over the hills as the travellers hurried home.",
    "The children laughed at the clown who juggled seven oranges.",
]
WORDS = "the quick brown fox jumps over the lazy dog while seven sailors paint a yellow boat".split()


def sh(argv, **kw):
    return subprocess.run(argv, check=True, capture_output=True, text=True, **kw)


def mono(x):
    return x.mean(axis=1)


def resample_to(x, rate, target):
    if rate == target:
        return x
    g = np.gcd(int(rate), int(target))
    return scipy.signal.resample_poly(x, int(target) // g, int(rate) // g)


def make_speech(tmp, seconds, rate=44100):
    """Real recorded speech (ALSA test voices) and espeak-ng sentences, joined with short pauses."""
    parts = []
    alsa = sorted(f for f in os.listdir("/usr/share/sounds/alsa") if f.endswith(".wav") and "Noise" not in f)
    for f in alsa:
        r, x = wavio.read(os.path.join("/usr/share/sounds/alsa", f))
        parts.append(resample_to(mono(x), r, rate))
        parts.append(np.zeros(int(0.25 * rate)))
    k = 0
    while sum(len(p) for p in parts) < seconds * rate:
        s = SENTENCES[k % len(SENTENCES)]
        voice = ["en-us", "en-gb", "en-us+f2", "en-gb-x-rp"][k % 4]
        path = os.path.join(tmp, f"s{k}.wav")
        sh(["espeak-ng", "-v", voice, "-s", str(140 + 10 * (k % 4)), "-w", path, s])
        r, x = wavio.read(path)
        parts.append(resample_to(mono(x), r, rate))
        parts.append(np.zeros(int((0.2 + 0.1 * (k % 3)) * rate)))
        k += 1
    x = np.concatenate(parts)[: int(seconds * rate)]
    return 0.7 * x / np.max(np.abs(x))


def known_map(seconds, seed=0):
    """Source time -> dub time, a smooth rate between about 0.8 and 1.25."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0, seconds, int(seconds * 100) + 1)
    rate = np.ones_like(t)
    for _ in range(3):
        period = rng.uniform(3.0, 9.0)
        rate += rng.uniform(0.05, 0.09) * np.sin(2 * np.pi * t / period + rng.uniform(0, 2 * np.pi))
    d = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(t))])
    return t, d


def make_dub(tmp, guide_path, seconds, rate, seed=0):
    t, d = known_map(seconds, seed)
    tm = os.path.join(tmp, "timemap.txt")
    with open(tm, "w") as f:
        for s, o in zip(t[25::25], d[25::25]):  # every 0.25 s; rubberband wants no "0 0" line
            f.write(f"{int(round(s * rate))} {int(round(o * rate))}\n")
    warped = os.path.join(tmp, "warped.wav")
    sh(["rubberband", "-q", "-3", "-M", tm, "-D", f"{d[-1]:.6f}", guide_path, warped])
    r, y = wavio.read(warped)
    y = mono(y)
    # A different microphone: less low end, more presence; and a noisy room at 20 dB SNR.
    b, a = scipy.signal.butter(2, 250 / (r / 2), "high")
    y = scipy.signal.lfilter(b, a, y)
    b, a = scipy.signal.butter(2, [2000 / (r / 2), 5000 / (r / 2)], "band")
    y = y + 0.8 * scipy.signal.lfilter(b, a, y)
    rng = np.random.default_rng(seed + 1)
    white = rng.standard_normal(len(y))
    pink = scipy.signal.lfilter([0.049922035, -0.095993537, 0.050612699, -0.004408786],
                                [1, -2.494956002, 2.017265875, -0.522189400], white)
    speech_rms = np.sqrt(np.mean(y[np.abs(y) > 0.01] ** 2))
    y = y + pink * speech_rms / np.sqrt(np.mean(pink ** 2)) * 10 ** (-20 / 20)
    y = 0.8 * y / np.max(np.abs(y))
    dub = os.path.join(tmp, "dub.wav")
    wavio.write(dub, r, y)
    return dub, t, d


def envelope(x, rate, fs=1000):
    """Loudness envelope at 1 kHz: rectified 1-4 kHz band, 10 ms smoothing, log."""
    b, a = scipy.signal.butter(2, [300 / (rate / 2), 4000 / (rate / 2)], "band")
    y = np.abs(scipy.signal.lfilter(b, a, x))
    n = int(len(y) * fs / rate)
    idx = (np.arange(n) * rate / fs).astype(int)
    cs = np.concatenate([[0], np.cumsum(y)])
    w = int(0.010 * rate)
    lo = np.clip(idx - w // 2, 0, len(y))
    hi = np.clip(idx + w // 2, 0, len(y))
    e = (cs[hi] - cs[lo]) / np.maximum(1, hi - lo)
    return np.log(e + 1e-4 * e.max())


def windowed_lags(ref, out, fs=1000, win=0.4, hop=0.1, max_lag=0.25, min_peak=0.6, margin=0.05):
    """Lag (s) of out against ref per speech window (positive = out late), and the windows skipped:
    out quiet there, a weak correlation peak, or a second peak (another syllable) nearly as high."""
    W, H, L = int(win * fs), int(hop * fs), int(max_lag * fs)
    loud_r = ref.max() - 3.0; loud_o = out.max() - 3.0
    lags, times, skipped = [], [], {"quiet": 0, "weak": 0, "ambiguous": 0}
    for s in range(L, min(len(ref), len(out)) - W - L, H):
        r = ref[s:s+W]
        if np.mean(r > loud_r - 2.5) < 0.3:
            continue  # pause in the guide: not counted at all
        if np.mean(out[s:s+W] > loud_o - 2.5) < 0.3:
            skipped["quiet"] += 1; continue
        r = r - r.mean()
        cs = np.empty(2 * L + 1)
        for i, k in enumerate(range(-L, L + 1)):
            o = out[s+k:s+k+W]; o = o - o.mean()
            cs[i] = np.dot(r, o) / (np.linalg.norm(r) * np.linalg.norm(o) + 1e-12)
        k = int(np.argmax(cs))
        if cs[k] < min_peak:
            skipped["weak"] += 1; continue
        # another local maximum, at least 40 ms away, nearly as high: the window cannot tell
        # which syllable matches
        others = [cs[i] for i in range(1, len(cs) - 1) if abs(i - k) >= 40 and cs[i] >= cs[i-1] and cs[i] >= cs[i+1]]
        if others and max(others) > cs[k] - margin:
            skipped["ambiguous"] += 1; continue
        frac = 0.0
        if 0 < k < len(cs) - 1:
            den = cs[k-1] - 2*cs[k] + cs[k+1]
            frac = 0.5 * (cs[k-1] - cs[k+1]) / den if den != 0 else 0.0
        lags.append((k - L + frac) / fs); times.append((s + W/2) / fs)
    return np.array(times), np.array(lags), skipped


def read_map(path):
    pts = []
    for line in open(path):
        line = line.split("#")[0].strip()
        m = re.match(r"^([-+0-9.eE]+)[,;\s]+([-+0-9.eE]+)$", line)
        if m:
            pts.append((float(m.group(1)), float(m.group(2))))
    return np.array(pts)


def known_warp_case(tfwarp, tmp, seconds, seed):
    rate = 44100
    guide = os.path.join(tmp, "guide.wav")
    x = make_speech(tmp, seconds, rate)
    wavio.write(guide, rate, x)
    dub, t, d = make_dub(tmp, guide, seconds, rate, seed)
    out = os.path.join(tmp, "out.wav")
    mp = os.path.join(tmp, "map.csv")
    rep = os.path.join(tmp, "report.json")
    cmd = [tfwarp, "align", guide, dub, out, "--map-out", mp, "--report", rep]
    t0 = time.perf_counter()
    sh(cmd)
    wall = time.perf_counter() - t0
    r_out, y = wavio.read(out)
    ref_env = envelope(x, rate)
    out_env = envelope(mono(y), r_out)
    times, lags, skipped = windowed_lags(ref_env, out_env)
    # Calibration without tfwarp's engine or map: the dub's own envelope moved by the known map.
    # Where even that is off by more than 45 ms the envelope cannot show timing (rubberband's
    # placement, EQ and noise change the envelope's shape there); those windows are left out
    # of OUT's figures and counted.
    _, dub_x = wavio.read(dub)
    dub_env = envelope(mono(dub_x), rate)
    moved = np.interp(np.interp(np.arange(len(ref_env)) / 1000.0, t, d) * 1000.0, np.arange(len(dub_env)), dub_env)
    c_times, c_lags, _ = windowed_lags(ref_env, moved)
    unmeasurable = set(np.round(c_times[np.abs(c_lags) > 0.045], 3))
    keep = np.array([round(x, 3) not in unmeasurable for x in times], dtype=bool)
    raw_err = np.abs(lags) * 1000
    err = raw_err[keep]
    # Map error: where tfwarp's map sends each dub instant vs where the known map came from.
    m = read_map(mp)
    src = t[:: 5]
    dub_t = np.interp(src, t, d)
    mapped = np.interp(dub_t, m[:, 0], m[:, 1])
    speech = np.interp(src * 1000, np.arange(len(ref_env)), ref_env) > ref_env.max() - 5.5
    map_err = np.abs(mapped - src)[speech] * 1000
    report = json.load(open(rep))
    return {
        "seconds": seconds,
        "windows": int(len(err)),
        "skipped": skipped,
        "unmeasurable": int((~keep).sum()),
        "raw_p95_ms": float(np.percentile(raw_err, 95)),
        "raw_max_ms": float(np.max(raw_err)),
        "calib_p95_ms": float(np.percentile(np.abs(c_lags) * 1000, 95)),
        "median_ms": float(np.median(err)),
        "p95_ms": float(np.percentile(err, 95)),
        "max_ms": float(np.max(err)),
        "map_median_ms": float(np.median(map_err)),
        "map_p95_ms": float(np.percentile(map_err, 95)),
        "map_max_ms": float(np.max(map_err)),
        "confidence": report.get("confidence"),
        "wall_s": wall,
        "tfwarp_ms": report["timing_ms"]["total"],
        "cmd": " ".join(os.path.basename(c) if c.startswith(tmp) else c for c in cmd),
    }


def first_sound(x, rate):
    e = np.abs(x)
    thr = 0.02 * e.max()
    return int(np.argmax(e > thr)) / rate


def word_take(tmp, tag, voice, speed, gaps, rate=22050):
    parts, onsets, pos = [], [], 0
    for k, w in enumerate(WORDS):
        path = os.path.join(tmp, f"{tag}_{k}.wav")
        sh(["espeak-ng", "-v", voice, "-s", str(speed), "-w", path, w])
        r, x = wavio.read(path)
        x = resample_to(mono(x), r, rate)
        onsets.append((pos + int(first_sound(x, rate) * rate)) / rate)
        parts.append(x)
        pos += len(x)
        g = np.zeros(int(gaps[k] * rate))
        parts.append(g)
        pos += len(g)
    y = np.concatenate(parts)
    path = os.path.join(tmp, f"{tag}.wav")
    wavio.write(path, rate, 0.7 * y / np.max(np.abs(y)))
    return path, np.array(onsets)


def two_voices_case(tfwarp, tmp):
    rng = np.random.default_rng(3)
    n = len(WORDS)
    guide, g_on = word_take(tmp, "g", "en-us", 165, np.full(n, 0.06))
    dub, d_on = word_take(tmp, "d", "en-gb+f3", 125, rng.uniform(0.04, 0.30, n))
    out = os.path.join(tmp, "voices_out.wav")
    mp = os.path.join(tmp, "voices_map.csv")
    rep = os.path.join(tmp, "voices.json")
    cmd = [tfwarp, "align", guide, dub, out, "--map-out", mp, "--report", rep]
    sh(cmd)
    m = read_map(mp)
    placed = np.interp(d_on, m[:, 0], m[:, 1])
    err = np.abs(placed - g_on) * 1000
    raw = np.abs(d_on - g_on * (d_on[-1] / g_on[-1])) * 1000
    return {
        "words": n,
        "guide_s": float(wavio.read(guide)[1].shape[0] / 22050),
        "dub_s": float(wavio.read(dub)[1].shape[0] / 22050),
        "median_ms": float(np.median(err)),
        "max_ms": float(np.max(err)),
        "uniform_median_ms": float(np.median(raw)),
        "confidence": json.load(open(rep)).get("confidence"),
        "per_word": [(w, round(float(e), 1)) for w, e in zip(WORDS, err)],
        "cmd": " ".join(os.path.basename(c) if c.startswith(tmp) else c for c in cmd),
    }


def write_results(path, text):
    begin, end = "<!-- align:begin -->", "<!-- align:end -->"
    old = open(path).read() if os.path.exists(path) else ""
    block = begin + "\n" + text.rstrip() + "\n" + end
    if begin in old and end in old:
        new = old[: old.index(begin)] + block + old[old.index(end) + len(end) :]
    else:
        new = old.rstrip() + "\n\n" + block + "\n"
    open(path, "w").write(new)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser()
    ap.add_argument("--tfwarp", default=os.path.join(here, "..", "build", "tfwarp"))
    ap.add_argument("--results", default=os.path.join(here, "RESULTS.md"))
    ap.add_argument("--no-write", action="store_true")
    a = ap.parse_args()
    tfwarp = os.path.abspath(a.tfwarp)
    with tempfile.TemporaryDirectory() as tmp:
        cases = []
        for seconds, seed in [(20, 0), (20, 7), (60, 11)]:
            sub = os.path.join(tmp, f"k{seed}")
            os.mkdir(sub)
            cases.append(known_warp_case(tfwarp, sub, seconds, seed))
            print(json.dumps(cases[-1]), flush=True)
        sub = os.path.join(tmp, "voices")
        os.mkdir(sub)
        voices = two_voices_case(tfwarp, sub)
        print(json.dumps(voices), flush=True)

    lines = [
        "## Dub-to-guide alignment (`tfwarp align`)",
        "",
        "`bench/align.py` (run: `/usr/bin/python3 bench/align.py --tfwarp build/tfwarp`). Guide: the ALSA",
        "test voices (/usr/share/sounds/alsa) joined with espeak-ng sentences, 44.1 kHz. Dub: the guide",
        "warped by a known smooth time map (local rate about 0.8-1.25) with `rubberband -3 -M map -D`,",
        "high-passed at 250 Hz, 2-5 kHz boosted, pink noise at 20 dB SNR. Aligned back with",
        "`tfwarp align guide.wav dub.wav out.wav --map-out map.csv --report report.json` (defaults:",
        "--max-shift 0.5, --max-rate 2). Error of OUT against GUIDE: windowed cross-correlation of",
        "loudness envelopes (400 ms windows, 100 ms hop, speech windows only); map error: tfwarp's map",
        "against the known one over speech. Targets: median <= 10 ms, p95 <= 30 ms, worst <= 45 ms.",
        "",
        "",
        "Windows skipped by the measurement: OUT quiet, correlation peak under 0.6, or a second peak",
        "(40+ ms away, another syllable) within 0.05 of the best (lag search +-250 ms). Calibration: the",
        "dub's envelope moved by the known map (no tfwarp engine or map) is measured the same way;",
        "windows where that is already off by > 45 ms cannot show timing and are left out (counted).",
        "With every measured window kept, the raw p95 / worst are given too.",
        "",
        "| dub | windows (skipped q/w/a, unmeasurable) | OUT vs GUIDE median / p95 / worst ms | raw p95 / worst | map error median / p95 / worst ms | confidence | tfwarp time |",
        "|---|---|---|---|---|---|---|",
    ]
    for c in cases:
        lines.append(
            f"| {c['seconds']} s | {c['windows']} ({c['skipped']['quiet']}/{c['skipped']['weak']}/{c['skipped']['ambiguous']}, {c['unmeasurable']}) "
            f"| {c['median_ms']:.1f} / {c['p95_ms']:.1f} / {c['max_ms']:.1f} | {c['raw_p95_ms']:.1f} / {c['raw_max_ms']:.1f} "
            f"| {c['map_median_ms']:.1f} / {c['map_p95_ms']:.1f} / {c['map_max_ms']:.1f} "
            f"| {c['confidence']:.2f} | {c['tfwarp_ms'] / 1000:.2f} s ({c['wall_s']:.2f} s wall) |")
    lines += [
        "",
        f"Two voices (en-us at 165 wpm as guide, en-gb+f3 at 125 wpm with other pauses as dub; {voices['words']}",
        f"words, each synthesised alone so its onset is known; {voices['guide_s']:.2f} s vs {voices['dub_s']:.2f} s):",
        f"word-onset error through the map, median {voices['median_ms']:.1f} ms, worst {voices['max_ms']:.1f} ms",
        f"(a uniform fit of the durations: median {voices['uniform_median_ms']:.1f} ms); confidence",
        f"{voices['confidence']:.2f}. Per word (ms): "
        + ", ".join(f"{w} {e}" for w, e in voices["per_word"]) + ".",
        "",
        "60 s dub: the `timing_ms.total` in the report (read, features, DTW, LCT warp, write) is the",
        "tfwarp time above; the target is under 2 s on this machine.",
    ]
    text = "\n".join(lines)
    print(text)
    if not a.no_write:
        write_results(a.results, text)


if __name__ == "__main__":
    main()
