#!/usr/bin/python3
"""Dub-to-guide alignment benchmark (design §7, §9).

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
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy.signal

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report  # noqa: E402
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


def windowed_lags(ref, out, fs=1000, win=0.4, hop=0.1, max_lag=0.25, min_peak=0.6, margin=0.05,
                  gate=None, ref_for_lag=None):
    """Lag (s) of out against ref per speech window (positive = out late), and the windows skipped:
    out quiet there, a weak correlation peak, or a second peak (another syllable) nearly as high.
    gate: the envelope whose loud windows are measured (default ref); ref_for_lag: the envelope
    out is correlated with (default ref)."""
    gate = ref if gate is None else gate
    lag_ref = ref if ref_for_lag is None else ref_for_lag
    W, H, L = int(win * fs), int(hop * fs), int(max_lag * fs)
    loud_r = gate.max() - 3.0; loud_o = out.max() - 3.0
    lags, times, skipped = [], [], {"quiet": 0, "weak": 0, "ambiguous": 0}
    for s in range(L, min(len(ref), len(out), len(lag_ref)) - W - L, H):
        if np.mean(gate[s:s+W] > loud_r - 2.5) < 0.3:
            continue  # pause in the guide: not counted at all
        if np.mean(out[s:s+W] > loud_o - 2.5) < 0.3:
            skipped["quiet"] += 1; continue
        r = lag_ref[s:s+W]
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
    ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    sh(cmd)
    ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    wall = time.perf_counter() - t0
    cpu = (ru1.ru_utime - ru0.ru_utime) + (ru1.ru_stime - ru0.ru_stime)
    r_out, y = wavio.read(out)
    ref_env = envelope(x, rate)
    out_env = envelope(mono(y), r_out)
    _, dub_x = wavio.read(dub)
    dub_env = envelope(mono(dub_x), rate)
    m = read_map(mp)
    g_axis = np.arange(len(ref_env)) / 1000.0
    # The dub's envelope moved by the known map (no tfwarp engine or map): what OUT should be.
    moved = np.interp(np.interp(g_axis, t, d) * 1000.0, np.arange(len(dub_env)), dub_env)
    # The dub's envelope moved by tfwarp's own map: what the engine was asked to produce.
    moved_tf = np.interp(np.interp(g_axis, m[:, 1], m[:, 0]) * 1000.0, np.arange(len(dub_env)), dub_env)

    # Primary: OUT against the dub moved by the known map, in the guide's speech windows. Both
    # come through the same recording chain (rubberband, EQ, noise), so the envelopes have the
    # same shape and the correlation finds the timing; GUIDE against OUT compares a clean
    # recording with a filtered, noisy one, whose envelopes differ in shape exactly where the
    # worst windows are (see "calibration").
    times, lags, skipped = windowed_lags(ref_env, out_env, gate=ref_env, ref_for_lag=moved)
    err = np.abs(lags) * 1000
    # Raw, as measured before: OUT against GUIDE, with and without the calibration exclusion.
    g_times, g_lags, g_skipped = windowed_lags(ref_env, out_env)
    c_times, c_lags, c_skipped = windowed_lags(ref_env, moved)
    cal = dict(zip(np.round(c_times, 3), c_lags))
    # A window the calibration could not measure (weak or ambiguous) is unmeasurable too; the
    # first version kept those, and they were its worst windows.
    keep = np.array([round(v, 3) in cal and abs(cal[round(v, 3)]) <= 0.045 for v in g_times], dtype=bool)
    raw_err = np.abs(g_lags) * 1000
    # Engine: OUT against the dub moved by tfwarp's map (within 10 ms of map(t)).
    e_times, e_lags, _ = windowed_lags(ref_env, out_env, gate=ref_env, ref_for_lag=moved_tf)
    eng = np.abs(e_lags) * 1000
    # Map error: where tfwarp's map sends each dub instant vs where the known map came from.
    src = t[:: 5]
    dub_t = np.interp(src, t, d)
    mapped = np.interp(dub_t, m[:, 0], m[:, 1])
    speech = np.interp(src * 1000, np.arange(len(ref_env)), ref_env) > ref_env.max() - 5.5
    map_err = np.abs(mapped - src)[speech] * 1000

    def known_map_error_ms(g):
        return (np.interp(np.interp(g, t, d), m[:, 0], m[:, 1]) - g) * 1000.0
    eng_at = dict(zip(np.round(e_times, 3), e_lags))
    out_at = dict(zip(np.round(times, 3), lags))
    worst = []
    for k in np.argsort(-raw_err)[:8]:
        c = round(float(g_times[k]), 3)
        span = known_map_error_ms(np.linspace(c - 0.2, c + 0.2, 41))
        worst.append({"guide_s": c, "out_vs_guide_ms": round(1000 * float(g_lags[k]), 1),
                      "calibration_ms": None if c not in cal else round(1000 * float(cal[c]), 1),
                      "out_vs_truth_ms": None if c not in out_at else round(1000 * float(out_at[c]), 1),
                      "engine_ms": None if c not in eng_at else round(1000 * float(eng_at[c]), 1),
                      "map_error_ms": [round(float(span.min()), 1), round(float(span.max()), 1)],
                      "map_rate": round(float((np.interp(np.interp(c + 0.05, t, d), m[:, 0], m[:, 1]) -
                                               np.interp(np.interp(c - 0.05, t, d), m[:, 0], m[:, 1])) / 0.1), 2)})
    e_worst = []
    for k in np.argsort(-eng)[:4]:
        c = float(e_times[k])
        e_worst.append({"guide_s": round(c, 2), "engine_ms": round(float(e_lags[k]) * 1000, 1),
                        "map_rate": round(float((np.interp(np.interp(c + 0.05, t, d), m[:, 0], m[:, 1]) -
                                                 np.interp(np.interp(c - 0.05, t, d), m[:, 0], m[:, 1])) / 0.1), 2)})
    rep_json = json.load(open(rep))
    return {
        "seconds": seconds,
        "windows": int(len(err)),
        "skipped": skipped,
        "median_ms": float(np.median(err)),
        "p95_ms": float(np.percentile(err, 95)),
        "max_ms": float(np.max(err)),
        "guide_windows": int(len(raw_err)),
        "guide_skipped": g_skipped,
        "guide_unmeasurable": int((~keep).sum()),
        "guide_median_ms": float(np.median(raw_err[keep])),
        "guide_p95_ms": float(np.percentile(raw_err[keep], 95)),
        "guide_max_ms": float(np.max(raw_err[keep])),
        "raw_p95_ms": float(np.percentile(raw_err, 95)),
        "raw_max_ms": float(np.max(raw_err)),
        "calib_p95_ms": float(np.percentile(np.abs(c_lags) * 1000, 95)),
        "calib_max_ms": float(np.max(np.abs(c_lags) * 1000)),
        "engine_median_ms": float(np.median(eng)),
        "engine_p95_ms": float(np.percentile(eng, 95)),
        "engine_max_ms": float(np.max(eng)),
        "engine_over_10ms": int((eng > 10).sum()),
        "engine_windows": int(len(eng)),
        "engine_worst": e_worst,
        "map_median_ms": float(np.median(map_err)),
        "map_p95_ms": float(np.percentile(map_err, 95)),
        "map_max_ms": float(np.max(map_err)),
        "worst_windows": worst,
        "rubberband_clicks": rubberband_click_error(tmp, t, d, seconds),
        "confidence": rep_json.get("confidence"),
        "wall_s": wall,
        "cpu_s": cpu,
        "tfwarp_ms": rep_json["timing_ms"]["total"],
        "cmd": " ".join(os.path.basename(c) if c.startswith(tmp) else c for c in cmd),
    }


def rubberband_click_error(tmp, t, d, seconds, rate=44100):
    """How exactly rubberband follows the known map: a click every 0.25 s through the same
    time map file, each click found again in its output (ms: median, worst)."""
    clicks = np.arange(0.1, seconds - 0.3, 0.25)
    x = np.zeros(int(seconds * rate))
    k = np.arange(int(0.004 * rate))
    for c in clicks:
        i = int(round(c * rate))
        x[i:i + len(k)] += 0.8 * np.sin(2 * np.pi * 3000 * k / rate) * np.exp(-k / (0.0006 * rate))
    src = os.path.join(tmp, "clicks.wav")
    wavio.write(src, rate, x)
    warped = os.path.join(tmp, "clicks_rb.wav")
    sh(["rubberband", "-q", "-3", "-M", os.path.join(tmp, "timemap.txt"), "-D", f"{d[-1]:.6f}", src, warped])
    r, y = wavio.read(warped)
    e = np.abs(mono(y))
    errs = []
    for c in clicks:
        want = np.interp(c, t, d)
        lo, hi = int((want - 0.1) * r), int((want + 0.1) * r)
        seg = e[max(lo, 0):hi]
        if len(seg) == 0:
            continue
        at = int(np.argmax(seg > 0.5 * seg.max()))  # onset: first sample over half the peak
        errs.append(abs((max(lo, 0) + at) / r - want) * 1000)
    errs = np.array(errs)
    return {"median_ms": float(np.median(errs)), "max_ms": float(np.max(errs)), "clicks": int(len(errs))}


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
        "--max-shift 0.5, --max-rate 2). OUT's timing error: windowed cross-correlation of loudness",
        "envelopes (below); map error: tfwarp's map against the known one over speech. Targets: median <= 10 ms, p95 <= 30 ms, worst <= 45 ms.",
        "",
        "**How OUT's timing is measured.** OUT's envelope is correlated, window by window (400 ms, 100 ms",
        "hop, the guide's speech windows, lag search +-250 ms), with the *dub's* envelope moved by the known",
        "map: what OUT must be if its timing follows the guide exactly. Both come through the same chain",
        "(rubberband, EQ, noise), so the envelopes have one shape and the peak is the timing. The first",
        "version correlated OUT with GUIDE (clean vs filtered and noisy): its worst windows (125-167 ms)",
        "were the measurement, not the alignment: in every one of them the dub moved by the *known* map",
        "(no tfwarp) measures the same lag against GUIDE (calibration column), the engine follows tfwarp's",
        "map there within a few ms, and the map is within 30 ms; two of them (11.35 s, 10.15 s) were kept",
        "only because the calibration could not measure them (weak/ambiguous) and the script then kept",
        "them instead of leaving them out. Those OUT-vs-GUIDE figures are kept below (with that fixed,",
        "and fully raw). The truth itself is checked: rubberband's placement of a click every 0.25 s",
        "through the same time map file (median / worst error).",
        "",
        "| dub | windows (skipped q/w/a) | **OUT vs truth** median / p95 / worst ms | engine vs tfwarp's map median / p95 / worst (windows > 10 ms) | map error median / p95 / worst ms | OUT vs GUIDE median / p95 / worst (unmeasurable left out) | raw OUT vs GUIDE p95 / worst | calibration GUIDE vs truth p95 / worst | rubberband clicks median / worst | confidence | tfwarp CPU (user+sys) / report's wall time |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for c in cases:
        sk = c["skipped"]
        rb = c["rubberband_clicks"]
        lines.append(
            f"| {c['seconds']} s | {c['windows']} ({sk['quiet']}/{sk['weak']}/{sk['ambiguous']}) "
            f"| **{c['median_ms']:.1f} / {c['p95_ms']:.1f} / {c['max_ms']:.1f}** "
            f"| {c['engine_median_ms']:.1f} / {c['engine_p95_ms']:.1f} / {c['engine_max_ms']:.1f} ({c['engine_over_10ms']} of {c['engine_windows']}) "
            f"| {c['map_median_ms']:.1f} / {c['map_p95_ms']:.1f} / {c['map_max_ms']:.1f} "
            f"| {c['guide_median_ms']:.1f} / {c['guide_p95_ms']:.1f} / {c['guide_max_ms']:.1f} ({c['guide_unmeasurable']}) "
            f"| {c['raw_p95_ms']:.1f} / {c['raw_max_ms']:.1f} | {c['calib_p95_ms']:.1f} / {c['calib_max_ms']:.1f} "
            f"| {rb['median_ms']:.1f} / {rb['max_ms']:.1f} "
            f"| {c['confidence']:.2f} | {c['cpu_s']:.2f} s / {c['tfwarp_ms'] / 1000:.2f} s |")
    c = cases[0]
    lines += [
        "",
        f"The worst raw OUT-vs-GUIDE windows of the first {c['seconds']} s dub, window by window (guide time of the",
        "window centre; calibration = the dub moved by the known map against GUIDE; truth = OUT against that",
        "moved dub; engine = OUT against the dub moved by tfwarp's map; map error = tfwarp's map minus the",
        "known one over the window, min..max; rate = tfwarp's local rate there):",
        "",
        "| window | OUT vs GUIDE ms | calibration ms | OUT vs truth ms | engine ms | map error ms | rate |",
        "|---|---|---|---|---|---|---|",
    ]
    fmt = lambda v: "skipped" if v is None else f"{v:.1f}"
    for w in c["worst_windows"]:
        lines.append(f"| {w['guide_s']:.2f} s | {w['out_vs_guide_ms']:.1f} | {fmt(w['calibration_ms'])} | {fmt(w['out_vs_truth_ms'])} "
                     f"| {fmt(w['engine_ms'])} | {w['map_error_ms'][0]:.1f} .. {w['map_error_ms'][1]:.1f} | {w['map_rate']:.2f} |")
    lines += ["", "Where the engine strays most from tfwarp's map (window centre, lag, local rate): " +
              "; ".join(f"{c2['seconds']} s dub: " + ", ".join(f"{w['guide_s']:.2f} s {w['engine_ms']:+.1f} ms at {w['map_rate']:.2f}"
                                                              for w in c2["engine_worst"][:3]) for c2 in cases) + "."]
    lines += [
        "",
        f"Two voices (en-us at 165 wpm as guide, en-gb+f3 at 125 wpm with other pauses as dub; {voices['words']}",
        f"words, each synthesised alone so its onset is known; {voices['guide_s']:.2f} s vs {voices['dub_s']:.2f} s):",
        f"word-onset error through the map, median {voices['median_ms']:.1f} ms, worst {voices['max_ms']:.1f} ms",
        f"(a uniform fit of the durations: median {voices['uniform_median_ms']:.1f} ms); confidence",
        f"{voices['confidence']:.2f}. Per word (ms): "
        + ", ".join(f"{w} {e}" for w, e in voices["per_word"]) + ".",
        "",
        "60 s dub: the whole `tfwarp align` process (read, features, DTW, LCT warp, write); CPU time of",
        "the process (the machine is shared, load 4-10), and the report's `timing_ms.total` (wall). Target:",
        "under 2 s on this machine.",
    ]
    text = "\n".join(lines)
    print(text)
    if not a.no_write:
        report.write_section("align", text, a.results)


if __name__ == "__main__":
    main()
