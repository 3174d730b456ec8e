#!/usr/bin/python3
"""Audio quality benchmark: tfwarp and the peers of design.md section 9 on synthetic signals
with exact ground truth, at r = 0.5, 0.75, 1.5 and 2, all in one run. Writes the tables into
bench/RESULTS.md (section 'quality') and prints them.

  /usr/bin/python3 bench/quality.py [--tfwarp build/tfwarp] [--keep DIR] [--no-write]

Rows 'ground truth', 'naive resample' and 'hard-cut repeat' are sanity references computed in
Python: the ground truth must score perfectly, the two bad warps must score badly.
"""
import argparse
import os
import sys
import tempfile
import time

import numpy as np
import scipy.signal

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import metrics as mt  # noqa: E402
import report  # noqa: E402
import signals as sg  # noqa: E402
import tools as tl  # noqa: E402
import wavio  # noqa: E402

RATIOS = (0.5, 0.75, 1.5, 2.0)

CALIBRATION = """Against design.md section 9's reference (r = 1.5): tone LSD (floor 60 dB under the
reference's maximum) and chirp LSD (chirp 200 -> 4000 Hz; with 200 -> 2000 Hz the WSOLA peers
score about 0.6x the reference) land within ~0.1 dB for R3, atempo, sox -s and SoundTouch.
'f0 RMSE cents' compares with the same tracker run on the ground truth (0 for the ground
truth); 'vs analytic' compares with the analytic curve, includes 1-2 cents of tracker error
and is the closer match to the reference's f0 column (WSOLA peers ~10% under it, R3 1.1 vs
2.6). Clicks: R3 12/12 with 12 events as in the reference; for the WSOLA peers the count kept
within +-10 ms depends on where the clicks fall on the peer's segment grid (moving the click
train changes SoundTouch between 1/12 and 7/12 and sox -s between 6/12 and 10/12; WSOLA
peers place clicks 10-30 ms early at r = 1.5), so their click columns match the reference
only roughly (events 19-21 as in the reference; sox -s doubles here, unlike there).
Signalsmith Stretch is its author's WASM build (npm signalsmith-stretch 1.3.2) run in Node by
../shared/anchors/signalsmith/make.sh's ss-stretch (presetDefault, exact length, latency
compensated); its samples are the library's, so the quality columns stand for it.
"""


def naive_resample(x, m):
    """Bad warp 1: resample to m samples (changes pitch by 1/r)."""
    return scipy.signal.resample(x, m, axis=0)


def hard_cut_repeat(x, m, block=1024):
    """Bad warp 2: output block b (1024 samples) copies the input block starting at
    round(b*1024*n/m) with no crossfade: blocks are repeated or skipped, hard cuts at joins."""
    n = len(x)
    y = np.zeros((m,) + x.shape[1:])
    for j0 in range(0, m, block):
        i0 = min(int(round(j0 * n / m)), n - 1)
        k = min(block, m - j0, n - i0)
        y[j0:j0 + k] = x[i0:i0 + k]
    return y


def evaluate(outs, r, inputs, truths):
    """Metrics for one tool at ratio r. outs: signal name -> array or None (failed)."""
    res = {}
    m = sg.out_length(r)
    lens = [mt.length_error(outs[k], m) for k in outs if outs[k] is not None]
    res["len"] = lens
    res["failed"] = [k for k in outs if outs[k] is None]
    if outs.get("tone") is not None:
        res["tone_lsd"] = mt.log_spectral_distance(outs["tone"], truths["tone"])
        res["tone_sc"] = mt.spectral_convergence_gt(outs["tone"], truths["tone"])
        res["f0"] = mt.f0_rmse_cents(outs["tone"], truths["tone"])
        res["f0a"] = mt.f0_rmse_cents_analytic(outs["tone"], sg.tone_f0(r, m))
    if outs.get("chirp") is not None:
        res["chirp_lsd"] = mt.log_spectral_distance(outs["chirp"], truths["chirp"])
    if outs.get("clicks") is not None:
        y = mt.fit(outs["clicks"], m)
        peak = mt.click_peak(inputs["clicks"])
        times = sg.click_times(r)
        res["kept"] = mt.clicks_kept(y, times, peak)
        res["events"] = mt.count_events(y, peak)
        res["onset"] = mt.median_abs(mt.onset_offsets_ms(y, times, peak))
    if outs.get("stereo") is not None:
        y = mt.fit(outs["stereo"], m)
        if y.shape[1] == 2:
            res["itd"] = abs(mt.itd_samples(y) - sg.STEREO_DELAY)
            res["coh"] = mt.coherence(y) - mt.coherence(inputs["stereo"])
    return res


COLUMNS = ["tool", "length exact", "tone LSD dB", "tone SC", "f0 RMSE cents", "f0 RMSE vs analytic", "chirp LSD dB",
           "clicks kept (>=-6 dB)", "events >-20 dB (12)", "onset offset ms (median)",
           "ITD error samples", "coherence - input's"]


def fmt_row(name, res):
    if res is None:
        return None
    if not res["len"]:
        return [name, "failed"] + ["–"] * (len(COLUMNS) - 2)
    worst = max(res["len"], key=abs)
    length = "yes" if worst == 0 and not res["failed"] else "no (%+d)" % worst
    if res["failed"]:
        length += ", failed: " + ",".join(res["failed"])

    def g(k, f):
        return f % res[k] if k in res else "–"
    return [name, length, g("tone_lsd", "%.2f"), g("tone_sc", "%.3f"), g("f0", "%.1f"),
            g("f0a", "%.1f"), g("chirp_lsd", "%.2f"),
            ("%d/%d" % (res["kept"], sg.CLICK_COUNT)) if "kept" in res else "–",
            g("events", "%d"), g("onset", "%.1f"), g("itd", "%.1f"), g("coh", "%+.3f")]


def sanity(results):
    """Ground truth must be perfect; both bad warps must be clearly bad (tone LSD > 3 dB)."""
    gt = results["ground truth (sanity)"]
    good = (gt["tone_lsd"] == 0 and gt["chirp_lsd"] == 0 and gt["f0"] == 0
            and gt["kept"] == sg.CLICK_COUNT and gt["events"] == sg.CLICK_COUNT
            and gt["onset"] == 0 and gt["itd"] < 0.05 and abs(gt["coh"]) < 0.01)
    for bad in ("naive resample (sanity)", "hard-cut repeat 1024 (sanity)"):
        good &= results[bad]["tone_lsd"] > 3 and results[bad]["chirp_lsd"] > 3
    return bool(good)


def selftest():
    """Tracker and metric sanity: prints numbers, returns True if all hold."""
    ok = True
    for r in RATIOS:
        gt = sg.tone(r)
        t, f = mt.track_f0(gt)
        true = sg.tone_f0(r, len(gt))[np.clip((t * sg.SR).astype(int), 0, len(gt) - 1)]
        keep = (t > 0.1) & (t < len(gt) / sg.SR - 0.1)
        bias = np.sqrt(np.mean((1200 * np.log2(f[keep] / true[keep])) ** 2))
        print("r=%g: track_f0 on ground truth vs analytic f0: %.2f cents RMS" % (r, bias))
        # At r = 0.5 the vibrato runs twice as fast through the tracker's window, which smooths
        # it more; the f0 column compares with the tracker on the ground truth, so this cancels.
        ok &= bias < (4.0 if r < 0.75 else 3.0)
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tfwarp", default="./build/tfwarp")
    ap.add_argument("--keep", help="keep inputs/outputs in this directory (default: temp dir)")
    ap.add_argument("--reuse", action="store_true",
                    help="with --keep: reuse the peers' existing outputs (tfwarp rows always rerun)")
    ap.add_argument("--no-write", action="store_true", help="do not touch RESULTS.md")
    args = ap.parse_args()

    t_start = time.time()
    ok = selftest()
    tmp = None
    if args.keep:
        work = args.keep
        os.makedirs(work, exist_ok=True)
    else:
        tmp = tempfile.TemporaryDirectory(prefix="tfwarp-quality-")
        work = tmp.name
    inputs = {k: f(1.0) for k, f in sg.SIGNALS.items()}
    for k, x in inputs.items():
        wavio.write(os.path.join(work, "%s.wav" % k), sg.SR, x)
    rows = tl.tools(args.tfwarp)
    notes = []
    tables = {}
    for r in RATIOS:
        m = sg.out_length(r)
        truths = {k: f(r) for k, f in sg.SIGNALS.items()}
        results = []
        results.append(("ground truth (sanity)", evaluate(truths, r, inputs, truths)))
        for name, build, avail, why in rows:
            if not avail:
                if r == RATIOS[0]:
                    notes.append("%s: not run (%s)" % (name, why))
                results.append((name + " (not run)", None))
                continue
            outs = {}
            for k in sg.SIGNALS:
                inp = os.path.join(work, "%s.wav" % k)
                out = os.path.join(work, "%s_%s_r%g.wav" % (
                    k, name.replace(" ", "_").replace("-", ""), r))
                if not (args.reuse and not name.startswith("tfwarp") and os.path.exists(out)):
                    if os.path.exists(out):
                        os.remove(out)
                    good, wall, _, err = tl.run(build(inp, out, sg.N, m, sg.SR))
                    if not good:
                        notes.append("%s on %s at r=%g failed: %s" % (name, k, r, err))
                outs[k] = wavio.read(out)[1] if os.path.exists(out) else None
            results.append((name, evaluate(outs, r, inputs, truths)))
        for bad, fn in (("naive resample (sanity)", naive_resample),
                        ("hard-cut repeat 1024 (sanity)", hard_cut_repeat)):
            results.append((bad, evaluate({k: fn(x, m) for k, x in inputs.items()},
                                          r, inputs, truths)))
        sane = sanity(dict(results))
        ok &= sane
        if not sane:
            notes.append("r=%g: sanity rows did not score as expected" % r)
        tables[r] = [fmt_row(n, res) if res is not None else [n] + ["–"] * (len(COLUMNS) - 1)
                     for n, res in results]
    elapsed = time.time() - t_start

    body = [report.header("Audio quality on synthetic signals (bench/quality.py)")]
    body.append("Signals: 3 s at 44.1 kHz (bench/signals.py); ground truth = re-synthesis with "
                "slowed controls, exactly M = round(r*N) samples. Metric definitions: "
                "docstrings of bench/metrics.py. Full run took %.0f s.\n" % elapsed)
    body.append(CALIBRATION)
    for r in RATIOS:
        body.append("### r = %g (output/input duration)\n" % r)
        body.append(report.table(COLUMNS, tables[r]))
    if notes:
        body.append("Notes:\n\n" + "\n".join("- " + n for n in notes) + "\n")
    if not ok:
        body.append("WARNING: metric self-test failed (see stdout).\n")
    text = "\n".join(body)
    print(text)
    if not args.no_write:
        report.write_section("quality", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
