#!/usr/bin/python3
"""Real-recording benchmark: speech (/usr/share/sounds/alsa, package alsa-utils), a drum
pattern built from hydrogen-data's GMRockKit hits, and longer espeak-ng speech; tfwarp and the
peers at r = 0.75 and 1.5 in one run. No ground truth exists, so it reports
  - spectral convergence against the hop-scaled input (metrics.spectral_convergence_hop), and
  - onset timing through the map (onsets detected in the output vs r * t of the input's).
Writes section 'real' of bench/RESULTS.md.

  /usr/bin/python3 bench/real.py [--tfwarp build/tfwarp] [--keep DIR] [--no-write]
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy.signal

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import metrics as mt  # noqa: E402
import quality  # noqa: E402
import report  # noqa: E402
import tools as tl  # noqa: E402
import wavio  # noqa: E402

SR = 44100
RATIOS = (0.75, 1.5)
ALSA = "/usr/share/sounds/alsa"
ALSA_FILES = ("Front_Center.wav", "Front_Left.wav", "Rear_Right.wav", "Side_Left.wav")
KIT = "/usr/share/hydrogen/data/drumkits/GMRockKit"
ESPEAK_TEXT = ("The quick brown fox jumps over the lazy dog. Time stretching should keep every "
               "consonant crisp, every vowel steady, and the rhythm of the sentence intact, "
               "whether the speech is slowed down or sped up.")


def _load44(path):
    rate, x = wavio.read(path)
    x = x.mean(axis=1)
    if rate != SR:
        g = np.gcd(rate, SR)
        x = scipy.signal.resample_poly(x, SR // g, rate // g)
    return x


def alsa_speech():
    """The four ALSA announcements, mono, resampled 48 -> 44.1 kHz, joined with 0.3 s gaps."""
    gap = np.zeros(int(0.3 * SR))
    parts = []
    for f in ALSA_FILES:
        parts += [_load44(os.path.join(ALSA, f)), gap]
    return np.concatenate(parts)


def drum_pattern(bars=2, bpm=110.0):
    """Rock beat from GMRockKit: kick on 1 and 3 (and the 'and' of 3), snare on 2 and 4, closed
    hat on every eighth; `bars` bars of 4/4 at `bpm`, mono, plus 1 s of tail."""
    kick = _load44(os.path.join(KIT, "Kick-Hard.wav"))
    snare = _load44(os.path.join(KIT, "Snare-Hard.wav"))
    hat = _load44(os.path.join(KIT, "HatClosed-Med.wav"))
    beat = 60.0 / bpm
    n = int((bars * 4 * beat + 1.0) * SR)
    x = np.zeros(n)

    def put(s, t, g):
        i = int(round(t * SR))
        k = min(len(s), n - i)
        x[i:i + k] += g * s[:k]
    for b in range(bars):
        t0 = b * 4 * beat
        for e in range(8):
            put(hat, t0 + e * beat / 2, 0.5)
        for q in (0, 2, 2.5):
            put(kick, t0 + q * beat, 0.9)
        for q in (1, 3):
            put(snare, t0 + q * beat, 0.8)
    return 0.9 * x / np.abs(x).max()


def espeak_speech(work):
    """About 10 s of en-us speech from espeak-ng (22.05 kHz, resampled to 44.1 kHz)."""
    p = os.path.join(work, "espeak_raw.wav")
    subprocess.run(["espeak-ng", "-w", p, "-v", "en-us", ESPEAK_TEXT], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return _load44(p)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tfwarp", default="./build/tfwarp")
    ap.add_argument("--keep")
    ap.add_argument("--no-write", action="store_true")
    args = ap.parse_args()
    t_start = time.time()
    tmp = None
    if args.keep:
        work = args.keep
        os.makedirs(work, exist_ok=True)
    else:
        tmp = tempfile.TemporaryDirectory(prefix="tfwarp-real-")
        work = tmp.name
    inputs, notes = {}, []
    for name, fn in (("alsa speech", alsa_speech), ("drums", drum_pattern),
                     ("espeak speech", lambda: espeak_speech(work))):
        try:
            inputs[name] = fn()[:, None]
        except (OSError, subprocess.CalledProcessError) as e:
            notes.append("%s: not available (%s)" % (name, e))
    for k, x in inputs.items():
        wavio.write(os.path.join(work, k.replace(" ", "_") + ".wav"), SR, x)
    onsets_in = {k: mt.detect_onsets(x) for k, x in inputs.items()}
    cols = ["tool", "length exact"]
    for k in inputs:
        cols += ["%s SC" % k, "%s onsets matched" % k, "%s onset offset ms (median)" % k,
                 "%s extra onsets" % k]
    tables = {}
    for r in RATIOS:
        rows = []
        entries = []
        for name, build, avail, why in tl.tools(args.tfwarp):
            if not avail:
                if r == RATIOS[0]:
                    notes.append("%s: not run (%s)" % (name, why))
                rows.append([name + " (not run)"] + ["–"] * (len(cols) - 1))
                continue
            outs = {}
            for k, x in inputs.items():
                inp = os.path.join(work, k.replace(" ", "_") + ".wav")
                out = os.path.join(work, "%s_%s_r%g.wav" % (
                    k.replace(" ", "_"), name.replace(" ", "_").replace("-", ""), r))
                if os.path.exists(out):
                    os.remove(out)
                good, _, _, err = tl.run(build(inp, out, len(x), int(round(r * len(x))), SR))
                if not good:
                    notes.append("%s on %s at r=%g failed: %s" % (name, k, r, err))
                outs[k] = wavio.read(out)[1] if os.path.exists(out) else None
            entries.append((name, outs))
        for bad, fn in (("naive resample (sanity)", quality.naive_resample),
                        ("hard-cut repeat 1024 (sanity)", quality.hard_cut_repeat)):
            entries.append((bad, {k: fn(x, int(round(r * len(x)))) for k, x in inputs.items()}))
        for name, outs in entries:
            lens = [len(y) - int(round(r * len(inputs[k]))) for k, y in outs.items()
                    if y is not None]
            worst = max(lens, key=abs) if lens else None
            row = [name, "failed" if worst is None else
                   ("yes" if worst == 0 else "no (%+d)" % worst)]
            for k, x in inputs.items():
                y = outs[k]
                if y is None:
                    row += ["–"] * 4
                    continue
                y = mt.fit(y, int(round(r * len(x))))
                sc = mt.spectral_convergence_hop(y, x, r)
                on = mt.onsets_through_map(mt.detect_onsets(y), onsets_in[k], r)
                row += ["%.3f" % sc, "%d/%d" % (on["matched"], on["expected"]),
                        "%.1f" % on["median_ms"], "%d" % on["extra"]]
            rows.append(row)
        tables[r] = rows
    elapsed = time.time() - t_start
    body = [report.header("Real recordings (bench/real.py)")]
    desc = ", ".join("%s %.1f s (%d onsets detected)" % (k, len(x) / SR, len(onsets_in[k]))
                     for k, x in inputs.items())
    body.append("Inputs (mono, 44.1 kHz): %s. SC = spectral convergence against the "
                "hop-scaled input (input |STFT| at hop 512, output's at hop r*512; 0 = same "
                "short-time spectra; metrics.spectral_convergence_hop); onsets: metrics.detect_onsets on input and "
                "output, matched within 50 ms of r*t (metrics.onsets_through_map). "
                "Full run took %.0f s.\n" % (desc, elapsed))
    for r in RATIOS:
        body.append("### r = %g\n" % r)
        body.append(report.table(cols, tables[r]))
    if notes:
        body.append("Notes:\n\n" + "\n".join("- " + s for s in notes) + "\n")
    text = "\n".join(body)
    print(text)
    if not args.no_write:
        report.write_section("real", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
