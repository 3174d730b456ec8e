#!/usr/bin/python3
"""Randomized dub-to-guide alignment benchmark: word-onset error of `tfwarp align` on takes it was
not tuned on, and whether its low-confidence segments tell where it is wrong.

Every case is drawn from one seed (no case can be tuned to on its own):
- voices: a sentence drawn from a word list, read by two espeak-ng voices and variants (guide and
  dub), each at a speed drawn from 100-200 wpm, with pauses between words drawn from 0.05-0.6 s;
- edited: as voices, but the dub says one or two other words (the max target does not apply);
- warped: the guide warped by `rubberband --timemap` along a known smooth map (local rate about
  0.8-1.25, as bench/align.py), so the true map is known.
The dub then gets, each with its own chance, pink noise (12-30 dB SNR), an EQ (sox highpass and
a peaking band) and room reverb (sox reverb).

Word onsets are known exactly: every word is synthesised alone, trimmed where its 5 ms RMS
envelope first and last reaches 40 dB under its peak (one rule for every word and voice), and
the takes are those trimmed words joined with the drawn pauses. The error of a word is
|map(dub onset) - guide onset| through `tfwarp align GUIDE DUB OUT --map-out map.csv --report r.json`
(default options, as bench/align.py). A word counts as flagged when its dub onset lies in a
segment the report marks poor (the segments `align` warns about on stderr).

Synthesised words are cached under /tmp/tfwarp_align_random (espeak-ng output, keyed by voice,
speed and word), built takes per seed and generator version.

Usage: bench/align_random.py [--tfwarp build/tfwarp] [--seed 1] [--cases 60] [--no-write]
       [--json out.json]
"""
import argparse
import concurrent.futures
import hashlib
import json
import os
import subprocess
import sys

import numpy as np
import scipy.signal

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import align as align_bench  # noqa: E402  (reuses its map reading and known smooth map)
import report  # noqa: E402
import wavio  # noqa: E402

GENERATOR = "v1"
CACHE = "/tmp/tfwarp_align_random"
RATE = 22050
LIMIT_MS = 45.0
DEFAULT_SEED = 1

WORDS = """
about above across after again against almost along always animal answer apple around autumn
baby back basket because before began behind below better between bicycle black blanket blue
bottle bread bridge bright brother brown building butter candle careful carry castle chair cheese
children circle city clean clock cloud coffee cold colour corner country cover dance daughter
desert dinner doctor dollar donkey dragon dream during early earth engine evening every family
farmer father feather finger flower follow forest forget friend garden gentle giant golden
government hammer happy harbour heavy holiday honey horse hundred island jacket journey kitchen
ladder language later lemon letter little machine market master measure middle minute mirror
money monkey morning mother mountain music narrow never number ocean orange paper pencil people
picture pocket potato quiet rabbit river rocket saddle sailor season second seven shadow silver
simple sister slowly small summer sunday table thousand thunder tiger today tomorrow travel
under valley village violin water window winter without woman yellow yesterday zebra
""".split()

VOICES = ["en-us", "en-gb", "en-gb-scotland", "en-gb-x-gbclan", "en-gb-x-rp", "en-gb-x-gbcwmd",
          "en-029", "en-us-nyc"]
VARIANTS = ["", "+m1", "+m2", "+m3", "+m4", "+m5", "+m6", "+m7", "+f1", "+f2", "+f3", "+f4",
            "+f5", "+klatt", "+klatt3", "+croak"]


def sh(argv):
    return subprocess.run(argv, check=True, capture_output=True, text=True)


def synth_word(word, voice, speed):
    """The word as espeak-ng says it alone, trimmed (module docstring), at RATE."""
    key = hashlib.sha1(f"{voice}|{speed}|{word}".encode()).hexdigest()[:16]
    raw = os.path.join(CACHE, "words", key + ".wav")
    if not os.path.exists(raw):
        os.makedirs(os.path.dirname(raw), exist_ok=True)
        tmp = raw + f".{os.getpid()}.tmp"
        sh(["espeak-ng", "-v", voice, "-s", str(speed), "-w", tmp, word])
        os.replace(tmp, raw)
    r, x = wavio.read(raw)
    x = align_bench.resample_to(align_bench.mono(x), r, RATE)
    w = int(0.005 * RATE)
    env = np.sqrt(np.convolve(x * x, np.ones(w) / w, mode="same"))
    above = np.nonzero(env >= env.max() * 10 ** (-40 / 20))[0]
    return x[above[0]:above[-1] + 1]


def join_words(pieces, pauses, lead, tail):
    """The take and each word's onset (s): lead silence, words with pauses[k] after word k."""
    parts, onsets, pos = [np.zeros(int(lead * RATE))], [], int(lead * RATE)
    for k, p in enumerate(pieces):
        onsets.append(pos / RATE)
        gap = np.zeros(int((pauses[k] if k < len(pauses) else tail) * RATE))
        parts += [p, gap]
        pos += len(p) + len(gap)
    y = np.concatenate(parts)
    return 0.7 * y / np.max(np.abs(y)), np.array(onsets)


def pink_noise(rng, n):
    white = rng.standard_normal(n)
    return scipy.signal.lfilter([0.049922035, -0.095993537, 0.050612699, -0.004408786],
                                [1, -2.494956002, 2.017265875, -0.522189400], white)


def degrade(path, x, rng):
    """The dub with noise, EQ and reverb, each drawn; returns the samples and what was done."""
    done = []
    effects = []
    if rng.random() < 0.5:
        hp = rng.uniform(80, 400)
        f, g = rng.uniform(1000, 5000), rng.uniform(-9, 9)
        effects += ["highpass", f"{hp:.0f}", "equalizer", f"{f:.0f}", "1q", f"{g:.1f}"]
        done.append(f"EQ hp {hp:.0f} Hz, {g:+.0f} dB at {f / 1000:.1f} kHz")
    if rng.random() < 0.4:
        rev, room = rng.uniform(20, 70), rng.uniform(30, 100)
        effects += ["reverb", f"{rev:.0f}", "50", f"{room:.0f}"]
        done.append(f"reverb {rev:.0f}/{room:.0f}")
    noise = rng.random() < 0.5
    snr = rng.uniform(12, 30)
    nz = pink_noise(rng, len(x))
    if effects:
        src, out = path + ".dry.wav", path + ".fx.wav"
        wavio.write(src, RATE, x)
        sh(["sox", src, out] + effects)
        x = align_bench.mono(wavio.read(out)[1])[: len(x)]
        os.remove(src)
        os.remove(out)
    if noise:
        speech_rms = np.sqrt(np.mean(x[np.abs(x) > 0.01] ** 2))
        x = x + nz * speech_rms / np.sqrt(np.mean(nz ** 2)) * 10 ** (-snr / 20)
        done.append(f"noise {snr:.0f} dB")
    return 0.8 * x / np.max(np.abs(x)), done


def draw_voice(rng):
    return VOICES[rng.integers(len(VOICES))] + VARIANTS[rng.integers(len(VARIANTS))]


def draw_take(rng, words):
    voice, speed = draw_voice(rng), int(rng.integers(100, 201))
    pauses = rng.uniform(0.05, 0.6, len(words) - 1)
    return voice, speed, pauses, rng.uniform(0.1, 0.5), rng.uniform(0.1, 0.5)


def warp_take(case_dir, guide_path, seconds, seed):
    """The guide through rubberband along align.py's known smooth map: (dub samples, t, d)."""
    t, d = align_bench.known_map(seconds, seed)
    tm = os.path.join(case_dir, "timemap.txt")
    with open(tm, "w") as f:
        for s, o in zip(t[25::25], d[25::25]):  # every 0.25 s; rubberband wants no "0 0" line
            f.write(f"{int(round(s * RATE))} {int(round(o * RATE))}\n")
    out = os.path.join(case_dir, "warped.wav")
    sh(["rubberband", "-q", "-3", "-M", tm, "-D", f"{d[-1]:.6f}", guide_path, out])
    return align_bench.mono(wavio.read(out)[1]), t, d


def build_case(seed, index, kind, case_dir):
    """Writes guide.wav and dub.wav into case_dir; returns the case's description and truth."""
    rng = np.random.default_rng([seed, index])
    words = list(rng.choice(WORDS, int(rng.integers(8, 17))))
    g_voice, g_speed, g_pauses, g_lead, g_tail = draw_take(rng, words)
    guide, g_on = join_words([synth_word(w, g_voice, g_speed) for w in words], g_pauses, g_lead, g_tail)
    guide_path = os.path.join(case_dir, "guide.wav")
    wavio.write(guide_path, RATE, guide)
    info = {"index": index, "kind": kind, "words": len(words), "guide_voice": f"{g_voice} {g_speed}"}
    dub_words = list(words)
    if kind == "warped":
        x, t, d = warp_take(case_dir, guide_path, len(guide) / RATE, seed * 1000 + index)
        d_on = np.interp(g_on, t, d)
        info["dub_voice"] = "warped guide"
    else:
        if kind == "edited":
            for k in rng.choice(len(words), int(rng.integers(1, 3)), replace=False):
                dub_words[k] = rng.choice([w for w in WORDS if w != words[k]])
        while True:
            d_voice, d_speed, d_pauses, d_lead, d_tail = draw_take(rng, dub_words)
            pieces = [synth_word(w, d_voice, d_speed) for w in dub_words]
            x, d_on = join_words(pieces, d_pauses, d_lead, d_tail)
            ratio = len(x) / len(guide)
            if 1 / 1.9 < ratio < 1.9:  # beyond align's default rate limit it refuses, by design
                break
        info["dub_voice"] = f"{d_voice} {d_speed}"
    x, done = degrade(os.path.join(case_dir, "dub"), x, rng)
    wavio.write(os.path.join(case_dir, "dub.wav"), RATE, x)
    info.update({"effects": done, "same_words": dub_words == words, "guide_onsets": g_on.tolist(),
                 "dub_onsets": d_on.tolist(), "guide_s": len(guide) / RATE, "dub_s": len(x) / RATE,
                 "changed": [k for k in range(len(words)) if dub_words[k] != words[k]]})
    return info


def case_kinds(count):
    """A fixed share of each kind, in a fixed order."""
    kinds = []
    for k in range(count):
        kinds.append("warped" if k % 5 == 4 else "edited" if k % 10 == 7 else "voices")
    return kinds


def prepare(seed, count):
    root = os.path.join(CACHE, f"{GENERATOR}-seed{seed}")
    infos = []
    for index, kind in enumerate(case_kinds(count)):
        case_dir = os.path.join(root, f"case{index:03d}")
        meta = os.path.join(case_dir, "case.json")
        if not os.path.exists(meta):
            os.makedirs(case_dir, exist_ok=True)
            info = build_case(seed, index, kind, case_dir)
            with open(meta + ".tmp", "w") as f:
                json.dump(info, f)
            os.replace(meta + ".tmp", meta)
        with open(meta) as f:
            info = json.load(f)
        info["dir"] = case_dir
        infos.append(info)
    return infos


def run_case(tfwarp, info, work, extra):
    out_dir = os.path.join(work, f"case{info['index']:03d}")
    os.makedirs(out_dir, exist_ok=True)
    mp, rep = os.path.join(out_dir, "map.csv"), os.path.join(out_dir, "report.json")
    cmd = [tfwarp, "align", os.path.join(info["dir"], "guide.wav"), os.path.join(info["dir"], "dub.wav"),
           os.path.join(out_dir, "out.wav"), "--map-out", mp, "--report", rep] + extra
    done = subprocess.run(cmd, capture_output=True, text=True)
    res = dict(info)
    # A refusal (the dub taken as unrelated) is the lowest confidence there is: the map is still
    # measured (--force), every word of the take counted as flagged.
    res["refused"] = done.returncode != 0 and "does not match" in done.stderr
    if res["refused"]:
        done = subprocess.run(cmd + ["--force"], capture_output=True, text=True)
    if done.returncode != 0:
        res["failed"] = done.stderr.strip()
        return res
    m = align_bench.read_map(mp)
    r = json.load(open(rep))
    g_on, d_on = np.array(info["guide_onsets"]), np.array(info["dub_onsets"])
    err = np.abs(np.interp(d_on, m[:, 0], m[:, 1]) - g_on) * 1000
    poor = [(s["dub_begin"], s["dub_end"]) for s in r["segments"] if s["poor"]]
    flagged = np.array([res["refused"] or any(a <= t < b for a, b in poor) for t in d_on], dtype=bool)
    res.update({"err_ms": err.tolist(), "flagged": flagged.tolist(), "confidence": r["confidence"],
                "poor_segments": len(poor), "segments": r["segments"], "ms": r["timing_ms"]["total"]})
    return res


def stats(err, flagged):
    err, flagged = np.asarray(err), np.asarray(flagged, dtype=bool)
    bad = err > LIMIT_MS
    return {"words": int(len(err)), "median": float(np.median(err)), "p95": float(np.percentile(err, 95)),
            "max": float(np.max(err)), "over": float(np.mean(bad)), "bad": int(bad.sum()),
            "flagged": int(flagged.sum()), "hits": int((bad & flagged).sum())}


def ratio_text(num, den):
    return "n/a" if den == 0 else f"{num / den:.2f} ({num}/{den})"


def summary_row(name, s):
    return [name, s["words"], f"{s['median']:.1f}", f"{s['p95']:.1f}", f"{s['max']:.1f}",
            f"{100 * s['over']:.1f} %", ratio_text(s["hits"], s["flagged"]), ratio_text(s["hits"], s["bad"])]


def section(seed, results):
    ok = [r for r in results if "failed" not in r]
    groups = [("all", ok), ("same words", [r for r in ok if r["same_words"]]),
              ("voices", [r for r in ok if r["kind"] == "voices"]),
              ("warped", [r for r in ok if r["kind"] == "warped"]),
              ("edited (other words in the dub)", [r for r in ok if r["kind"] == "edited"])]
    rows = []
    for name, group in groups:
        if group:
            rows.append(summary_row(name, stats(sum((r["err_ms"] for r in group), []),
                                                sum((r["flagged"] for r in group), []))))
    same = [r for r in ok if r["same_words"]]
    same_over = [r for r in same if max(r["err_ms"]) > LIMIT_MS]
    name = "align_random" if seed == DEFAULT_SEED else f"align_random_seed{seed}"
    title = "Randomized alignment (`tfwarp align`, word onsets)" + (
        "" if seed == DEFAULT_SEED else f", held-out seed {seed}")
    text = report.header(title) + "\n"
    text += (f"`bench/align_random.py`: {len(results)} cases drawn from seed {seed} (voices: two espeak-ng "
             "voices/variants, 100-200 wpm, pauses 0.05-0.6 s; edited: the dub says 1-2 other words; warped: "
             "the guide through `rubberband --timemap` along a known smooth map); the dub with drawn noise, "
             "EQ and sox reverb. Word onsets known exactly (each word synthesised alone, trimmed at -40 dB "
             "and joined). Error: |map(dub onset) - guide onset| through `--map-out`; flagged: the word's "
             "dub onset lies in a segment the report marks poor. Targets: median <= 10 ms, p95 <= 30 ms, "
             "max <= 45 ms on every same-words case; every word > 45 ms flagged.\n\n")
    if len(ok) < len(results):
        text += f"Failed runs: {len(results) - len(ok)} (" + "; ".join(
            f"case {r['index']}: {r['failed']}" for r in results if "failed" in r) + ").\n\n"
    text += report.table(["cases", "words", "median ms", "p95 ms", "max ms", "words > 45 ms",
                          "precision (flagged words > 45 ms)", "recall (words > 45 ms flagged)"], rows)
    text += (f"\nSame-words cases with a word > {LIMIT_MS:.0f} ms: {len(same_over)} of {len(same)}. "
             f"Refused as unrelated (below --min-confidence; measured with --force, every word flagged): "
             f"{sum(r['refused'] for r in ok)} of {len(ok)}. "
             f"Mean `align` time {np.mean([r['ms'] for r in ok]):.0f} ms (report's timing_ms.total).\n\n")
    case_rows = []
    for r in results:
        fx = ", ".join(r["effects"]) or "clean"
        head = [r["index"], r["kind"] + (" (refused)" if r.get("refused") else ""), f"{r['guide_voice']} / {r['dub_voice']}", fx,
                f"{r['guide_s']:.1f} / {r['dub_s']:.1f}"]
        if "failed" in r:
            case_rows.append(head + ["failed"] + [""] * 4)
            continue
        s = stats(r["err_ms"], r["flagged"])
        case_rows.append(head + [s["words"], f"{s['median']:.1f}", f"{s['p95']:.1f}", f"{s['max']:.1f}",
                                 f"{s['bad']} / {s['hits']} / {s['flagged']}"])
    text += "<details><summary>Per case</summary>\n\n"
    text += report.table(["case", "kind", "guide / dub voice wpm", "dub effects", "guide / dub s", "words",
                          "median ms", "p95 ms", "max ms", "> 45 ms / of those flagged / flagged"],
                         case_rows)
    text += "\n</details>\n"
    return name, text


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser()
    ap.add_argument("--tfwarp", default=os.path.join(here, "..", "build", "tfwarp"))
    ap.add_argument("--results", default=os.path.join(here, "RESULTS.md"))
    ap.add_argument("--seed", type=int, default=DEFAULT_SEED)
    ap.add_argument("--cases", type=int, default=60)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--align-args", default="", help="more options for tfwarp align (then nothing is written)")
    ap.add_argument("--json", help="write every case's per-word figures here")
    ap.add_argument("--no-write", action="store_true")
    a = ap.parse_args()
    tfwarp = os.path.abspath(a.tfwarp)
    infos = prepare(a.seed, a.cases)
    work = os.path.join(CACHE, f"run-{os.getpid()}")
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        results = list(pool.map(lambda i: run_case(tfwarp, i, work, a.align_args.split()), infos))
    subprocess.run(["rm", "-rf", work])
    if a.json:
        with open(a.json, "w") as f:
            json.dump(results, f)
    name, text = section(a.seed, results)
    print(text)
    if not a.no_write and not a.align_args:
        report.write_section(name, text, a.results)


if __name__ == "__main__":
    main()
