#!/usr/bin/python3
"""Real-recording benchmark on the corpus of bench/music_corpus.py (music rendered by
fluidsynth, grooves of recorded drum hits, recorded and espeak-ng speech): tfwarp, Rubber Band
R3 and Signalsmith Stretch side by side at r = 0.5, 0.75, 1.5 and 2. No ground truth exists,
so it reports the proxies of bench/proxies.py:
  - onsets out/in and onset F1 within 30 ms after scaling the output's onset times by 1/r;
  - round-trip LSD (r, then 1/r with the same tool, against the input);
  - the largest 1/3-octave long-term band change within 30 dB of the strongest band;
  - voiced frames kept, on speech.
Peers' outputs are cached (bench/out/real_cache, or --cache) since they never change; tfwarp
always runs. Writes section 'real' of bench/RESULTS.md.

  /usr/bin/python3 bench/real.py [--tfwarp build/tfwarp] [--ratios 0.75,1.5] [--only WORD]
      [--jobs 2] [--detail] [--no-write]
"""
import argparse
import concurrent.futures
import os
import sys
import time

import numpy as np

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import metrics as mt  # noqa: E402
import music_corpus  # noqa: E402
import proxies  # noqa: E402
import report  # noqa: E402
import tools as tl  # noqa: E402
import wavio  # noqa: E402

SR = 44100
RATIOS = (0.5, 0.75, 1.5, 2.0)
TOOLS = ("tfwarp", "Rubber Band R3", "Signalsmith Stretch")
KINDS = ("music", "drums", "speech")
PEER_CACHE = os.path.join(HERE, "out", "real_cache")


def _stretch(build, inp, out, n, m, cache_ok):
    if cache_ok and os.path.exists(out) and os.path.getmtime(out) >= os.path.getmtime(inp):
        return wavio.read(out)[1], None
    if os.path.exists(out):
        os.remove(out)
    good, _, _, err = tl.run(build(inp, out, n, m, SR))
    if not good or not os.path.exists(out):
        return None, err or "failed"
    return wavio.read(out)[1], None


def one_case(tool, build, entry, x, r, folder, in_onsets):
    """Stretch, round trip and proxies of one tool on one file at one r."""
    n, m = len(x), int(round(r * len(x)))
    base = os.path.join(folder, "%s_r%g" % (entry["file"][:-4], r))
    cache_ok = tool != "tfwarp"
    y, err = _stretch(build, entry["path"], base + ".wav", n, m, cache_ok)
    if y is None:
        return None, err
    z, err = _stretch(build, base + ".wav", base + "_back.wav", m, n, cache_ok)
    exact = len(y) == m
    y = mt.fit(y, m)
    p = proxies.all_proxies(x, y, z, r, speech=entry["kind"] == "speech", in_onsets=in_onsets)
    p["exact"] = exact
    return p, err


def run_all(args, entries, inputs):
    avail = {name: (b, ok, why) for name, b, ok, why in tl.tools(args.tfwarp, with_fixed=False)}
    results, notes = {}, []
    jobs = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as ex:
        for tool in TOOLS:
            b, ok, why = avail[tool]
            if not ok:
                notes.append("%s: not run (%s)" % (tool, why))
                continue
            folder = os.path.join(args.work if tool == "tfwarp" else args.cache,
                                  tool.replace(" ", "_"))
            os.makedirs(folder, exist_ok=True)
            for r in args.ratios:
                for e in entries:
                    x, ons = inputs[e["file"]]
                    jobs.append(((tool, r, e["file"]),
                                 ex.submit(one_case, tool, b, e, x, r, folder, ons)))
        for key, fut in jobs:
            p, err = fut.result()
            if p is None:
                notes.append("%s on %s at r=%g failed: %s" % (key[0], key[2], key[1], err))
                continue
            results[key] = p
    return results, notes


def _mean(v):
    v = [a for a in v if a == a]
    return float(np.mean(v)) if v else float("nan")


def summarise(results, entries, tool, r, kind):
    ps = [results.get((tool, r, e["file"])) for e in entries if e["kind"] == kind]
    ps = [p for p in ps if p is not None]
    if not ps:
        return None
    worst = max(ps, key=lambda p: abs(p["band_db"]))
    return {"ratio": _mean([p["ratio"] for p in ps]), "f1": _mean([p["f1"] for p in ps]),
            "rt_lsd": _mean([p["rt_lsd"] for p in ps]), "band_db": worst["band_db"],
            "band_hz": worst["band_hz"], "voiced": _mean([p.get("voiced", np.nan) for p in ps]),
            "worst_ratio": max((p["ratio"] for p in ps), key=lambda v: abs(v - 1)),
            "exact": all(p["exact"] for p in ps), "n": len(ps)}


def tables(results, entries, ratios, kinds):
    cols = ["tool"]
    for k in kinds:
        cols += ["%s onsets out/in" % k, "%s F1" % k, "%s round-trip LSD dB" % k,
                 "%s worst band dB" % k]
        if k == "speech":
            cols.append("voiced kept")
    out, verdicts = {}, []
    for r in ratios:
        rows = []
        for tool in TOOLS:
            row = [tool]
            for k in kinds:
                s = summarise(results, entries, tool, r, k)
                if s is None:
                    row += ["–"] * (5 if k == "speech" else 4)
                    continue
                row += ["%.2f" % s["ratio"], "%.3f" % s["f1"], "%.2f" % s["rt_lsd"],
                        "%+.1f (%s Hz)" % (s["band_db"], _hz(s["band_hz"]))]
                if k == "speech":
                    row.append("%.0f %%" % (100 * s["voiced"]))
            rows.append(row)
        out[r] = (cols, rows)
        verdicts += [(r, k, targets(results, entries, r, k)) for k in kinds]
    return out, verdicts


def _hz(f):
    return "%.0f" % f if f < 1000 else "%.1fk" % (f / 1000)


def targets(results, entries, r, kind):
    """Which of the issue's targets tfwarp meets on one kind at one r (per file for onset
    count and band change, on means against the best peer for F1 and round trip)."""
    tf = summarise(results, entries, "tfwarp", r, kind)
    peers = [summarise(results, entries, t, r, kind) for t in TOOLS[1:]]
    peers = [p for p in peers if p is not None]
    if tf is None or not peers:
        return {}
    files = [results.get(("tfwarp", r, e["file"])) for e in entries if e["kind"] == kind]
    files = [p for p in files if p is not None]
    v = {"onsets within 10 %": all(abs(p["ratio"] - 1) <= 0.10 for p in files),
         "F1 within 0.03": tf["f1"] >= max(p["f1"] for p in peers) - 0.03,
         "round trip within 0.3 dB": tf["rt_lsd"] <= min(p["rt_lsd"] for p in peers) + 0.3,
         "bands within 2 dB": all(abs(p["band_db"]) <= 2.0 for p in files)}
    if kind == "speech":
        v["voiced >= 90 %"] = all(p.get("voiced", 0) >= 0.9 for p in files)
    return v


def detail(results, entries, ratios):
    cols = ["file", "r"] + ["%s %s" % (t.split()[0], q) for t in TOOLS
                            for q in ("out/in", "F1", "RT LSD", "band dB")]
    rows = []
    for e in entries:
        for r in ratios:
            row = [e["file"], "%g" % r]
            for t in TOOLS:
                p = results.get((t, r, e["file"]))
                row += (["%.2f" % p["ratio"], "%.3f" % p["f1"], "%.2f" % p["rt_lsd"],
                         "%+.1f@%s" % (p["band_db"], _hz(p["band_hz"]))] if p else ["–"] * 4)
            rows.append(row)
    return report.table(cols, rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tfwarp", default="./build/tfwarp")
    ap.add_argument("--ratios", default=",".join("%g" % r for r in RATIOS))
    ap.add_argument("--only", help="files whose name contains this word")
    ap.add_argument("--work", default=os.path.join(HERE, "out", "real_tfwarp"))
    ap.add_argument("--cache", default=PEER_CACHE)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--detail", action="store_true", help="print a per-file table too")
    ap.add_argument("--no-write", action="store_true")
    args = ap.parse_args()
    args.ratios = [float(s) for s in args.ratios.split(",")]
    t0 = time.time()
    entries = [e for e in music_corpus.entries() if e["kind"] in KINDS and
               (not args.only or args.only in e["file"])]
    inputs = {}
    for e in entries:
        x = wavio.read(e["path"])[1][:, 0]
        inputs[e["file"]] = (x, mt.detect_onsets(x))
    results, notes = run_all(args, entries, inputs)
    kinds = [k for k in KINDS if any(e["kind"] == k for e in entries)]
    tabs, verdicts = tables(results, entries, args.ratios, kinds)
    body = [report.header("Real recordings (bench/real.py)")]
    desc = ", ".join("%d %s" % (sum(e["kind"] == k for e in entries), k) for k in kinds)
    body.append(
        "Corpus of bench/music_corpus.py (%s files, mono 44.1 kHz, 9-18 s each). Proxies "
        "(bench/proxies.py): onsets out/in and F1 within 30 ms after scaling output onset "
        "times by 1/r (metrics.detect_onsets); round-trip LSD (r then 1/r with the same tool); "
        "worst band: the largest 1/3-octave long-term change among bands within 30 dB of the "
        "strongest, worst file; voiced kept: voiced frames out/in (YIN). Means over files. "
        "Full run took %.0f s.\n" % (desc, time.time() - t0))
    for r in args.ratios:
        body.append("### r = %g\n" % r)
        body.append(report.table(*tabs[r]))
    lines = []
    for r, k, v in verdicts:
        if v:
            miss = [name for name, ok in v.items() if not ok]
            lines.append("- r = %g, %s: %s" % (r, k, "all met" if not miss else
                                               "missed: " + "; ".join(miss)))
    body.append("Targets for tfwarp (onset count and bands per file; F1 and round trip on "
                "the mean against the best of R3 and Signalsmith):\n\n" + "\n".join(lines)
                + "\n")
    if notes:
        body.append("Notes:\n\n" + "\n".join("- " + s for s in notes) + "\n")
    text = "\n".join(body)
    print(text)
    if args.detail:
        print(detail(results, entries, args.ratios))
    if not args.no_write:
        report.write_section("real", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
