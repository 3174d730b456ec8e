#!/usr/bin/env python3
"""A fixed corpus of tfwarp outputs, to check that a change which should not change any output
does not.

    bench/identity.py run BIN OUTDIR      # run every case with the tfwarp binary BIN
    bench/identity.py compare DIR_A DIR_B # exit 1 when any output differs

Cases: the project's media at several factors and sample formats, time maps, sync, align,
cycle and info reports, motion stretch and loop of media/walk.bvh and of the shared captures
in ../shared/media/motion (when present), CSV tracks, plots. Reports are compared without
their timing_ms and threads; float WAVs without the PEAK chunk's time stamp (libsndfile writes the clock).
"""
import json
import re
import os
import struct
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MEDIA = ROOT / "media"
SHARED = (ROOT.parent / "shared" / "media" / "motion").resolve()  # one path through links


def sox(*args):
    subprocess.run(["sox", *map(str, args)], check=True)


def make_inputs(d):
    """Derived inputs in d: other sample formats, channel counts and containers."""
    sox(MEDIA / "voice.wav", "-b", "24", d / "voice24.wav")
    sox(MEDIA / "voice.wav", "-e", "floating-point", "-b", "32", d / "voicef.wav")
    sox(MEDIA / "tone.wav", d / "tone.flac")
    sox("-M", MEDIA / "tone.wav", MEDIA / "clicks.wav", d / "stereo.wav")
    sox("-M", MEDIA / "tone.wav", MEDIA / "clicks.wav", MEDIA / "tone.wav", d / "three.wav")
    (d / "map.csv").write_text("input_s,output_s\n0,0\n1.0,1.8\n2.5,3.0\n")
    (d / "markers.csv").write_text("0.5,0.7\n1.5,2.4\n")


def cases(d):
    """(name, argument list) pairs; {o} is the case's output folder."""
    m = MEDIA
    out = []
    for f in ["voice", "tone", "clicks"]:
        for r in ["0.5", "0.8", "1", "1.25", "1.5", "2", "4"]:
            out.append((f"stretch_{f}_{r}", ["stretch", m / f"{f}.wav", "{o}/out.wav", "--factor", r,
                                             "--report", "{o}/report.json"]))
    for f in ["voice24.wav", "voicef.wav", "tone.flac", "stereo.wav", "three.wav"]:
        for r in ["0.8", "1.25"]:
            ext = Path(f).suffix
            out.append((f"stretch_{f}_{r}", ["stretch", d / f, "{o}/out" + ext, "--factor", r]))
    out.append(("stretch_stereo_threads1", ["stretch", d / "stereo.wav", "{o}/out.wav", "--factor", "1.3",
                                            "--threads", "1"]))
    out.append(("stretch_stereo_threads2", ["stretch", d / "stereo.wav", "{o}/out.wav", "--factor", "1.3",
                                            "--threads", "2"]))
    out.append(("stretch_window", ["stretch", m / "tone.wav", "{o}/out.wav", "--factor", "1.5",
                                   "--window", "1024"]))
    out.append(("stretch_length", ["stretch", m / "voice.wav", "{o}/out.wav", "--length", "100000"]))
    out.append(("stretch_duration", ["stretch", m / "voice.wav", "{o}/out.wav", "--duration", "7.25"]))
    out.append(("stretch_timemap", ["stretch", m / "tone.wav", "{o}/out.wav", "--timemap", d / "map.csv"]))
    out.append(("sync_wav", ["sync", m / "voice.wav", "{o}/out.wav", "--to", m / "tone.wav",
                             "--report", "{o}/report.json"]))
    out.append(("sync_resample", ["sync", m / "voice.wav", "{o}/out.wav", "--to", m / "tone.wav",
                                  "--method", "resample"]))
    out.append(("sync_markers", ["sync", m / "tone.wav", "{o}/out.wav", "--to", m / "voice.wav",
                                 "--markers", d / "markers.csv"]))
    out.append(("sync_bvh", ["sync", m / "walk.bvh", "{o}/out.bvh", "--to", m / "voice.wav",
                             "--report", "{o}/report.json"]))
    out.append(("sync_beats", ["sync", m / "walk.bvh", "{o}/out.bvh", "--to", d / "beats.wav", "--beats"]))
    out.append(("align", ["align", m / "guide.wav", m / "dub_take.wav", "{o}/out.wav",
                          "--map-out", "{o}/map.csv", "--report", "{o}/report.json"]))
    out.append(("align_mouth", ["align", m / "guide.wav", m / "dub_take.wav", "{o}/out.wav",
                                "--retime-motion", m / "guide_mouth.csv", "{o}/mouth.csv"]))
    out.append(("align_protect", ["align", m / "guide.wav", m / "dub_take.wav", "{o}/out.wav",
                                  "--protect", "0.5-1.0", "--map-out", "{o}/map.json"]))
    for f in ["voice", "tone"]:
        out.append((f"cycle_{f}", ["cycle", m / f"{f}.wav", "--json"]))
    out.append(("cycle_walk", ["cycle", m / "walk.bvh", "--json"]))
    out.append(("info_walk", ["info", m / "walk.bvh", "--json"]))
    out.append(("info_voice", ["info", m / "voice.wav", "--json"]))
    for r in ["0.5", "1.5", "2"]:
        out.append((f"walk_{r}", ["stretch", m / "walk.bvh", "{o}/out.bvh", "--factor", r,
                                  "--report", "{o}/report.json"]))
    out.append(("walk_inplace", ["stretch", m / "walk.bvh", "{o}/out.bvh", "--factor", "2", "--root", "inplace"]))
    out.append(("walk_free", ["stretch", m / "walk.bvh", "{o}/out.bvh", "--factor", "2", "--feet", "free"]))
    out.append(("walk_resample", ["stretch", m / "walk.bvh", "{o}/out.bvh", "--factor", "1.3",
                                  "--method", "resample"]))
    out.append(("walk_loop", ["loop", m / "walk.bvh", "{o}/out.bvh", "--cycles", "3"]))
    out.append(("walk_loop_inplace", ["loop", m / "walk.bvh", "{o}/out.bvh", "--cycles", "2", "--root", "inplace"]))
    out.append(("mouth_stretch", ["stretch", m / "guide_mouth.csv", "{o}/out.csv", "--factor", "1.4"]))
    out.append(("plot_curves", ["plot", m / "walk.bvh", "--png", "{o}/out.png"]))
    out.append(("plot_tf", ["plot", m / "voice.wav", "--png", "{o}/out.png", "--what", "tf"]))
    out.append(("plot_cycle", ["plot", m / "walk.bvh", "--png", "{o}/out.png", "--what", "cycle"]))
    if SHARED.is_dir():
        for bvh in sorted(SHARED.glob("*.bvh")):
            for r in ["0.5", "2"]:
                out.append((f"{bvh.stem}_{r}", ["stretch", bvh, "{o}/out.bvh", "--factor", r,
                                                "--report", "{o}/report.json"]))
            out.append((f"{bvh.stem}_loop", ["loop", bvh, "{o}/out.bvh", "--cycles", "2"]))
            out.append((f"{bvh.stem}_cycle", ["cycle", bvh, "--json"]))
    return out


def run(binary, outdir):
    outdir = Path(outdir)
    inputs = outdir / "_inputs"
    inputs.mkdir(parents=True, exist_ok=True)
    make_inputs(inputs)
    # A beat track for sync --beats: clicks at 100 BPM for 12 s.
    sox("-n", "-r", "44100", inputs / "tick.wav", "synth", "0.02", "sine", "2000", "fade", "0", "0.02", "0.015")
    sox("-n", "-r", "44100", inputs / "gap.wav", "trim", "0", "0.58")
    sox(*([inputs / "tick.wav", inputs / "gap.wav"] * 20), inputs / "beats.wav")
    for name, args in cases(inputs):
        o = outdir / name
        o.mkdir(exist_ok=True)
        argv = [str(binary)] + [str(a).replace("{o}", str(o)) for a in args]
        p = subprocess.run(argv, capture_output=True, text=True)
        (o / "stdout").write_text(p.stdout)
        (o / "exit").write_text(f"{p.returncode}\n{p.stderr}")
    (outdir / "_root").write_text(str(ROOT))
    print(f"{len(cases(inputs))} cases in {outdir}")


def wav_without_peak(data):
    """A WAV's bytes with the PEAK chunk's time stamp zeroed."""
    i = data.find(b"PEAK")
    if i >= 0 and i + 16 <= len(data):
        data = data[:i + 12] + b"\0\0\0\0" + data[i + 16:]
    return data


def normalised(path, top):
    data = path.read_bytes()
    if path.suffix in (".json", ".csv") or path.name in ("stdout", "exit"):
        data = data.replace(str(top.resolve()).encode(), b"@OUT")
        root = top / "_root"
        if root.exists():  # the checkout the run was made in
            data = data.replace(root.read_text().strip().encode(), b"@ROOT")
        data = re.sub(rb"; [0-9.]+ m?s(?=\n|$)", b"", data)  # the summary line's run time
    if path.suffix == ".wav":
        return wav_without_peak(data)
    if path.suffix == ".json" or path.name == "stdout":
        try:
            doc = json.loads(data)
        except ValueError:
            return data
        strip_timing(doc)
        return json.dumps(doc, sort_keys=True).encode()
    return data


def strip_timing(doc):
    if isinstance(doc, dict):
        doc.pop("timing_ms", None)
        doc.pop("threads", None)  # the default follows the load average; outputs do not
        for v in doc.values():
            strip_timing(v)
    elif isinstance(doc, list):
        for v in doc:
            strip_timing(v)


def compare(a, b):
    a, b = Path(a), Path(b)
    files_a = {p.relative_to(a) for p in a.rglob("*") if p.is_file() and "_inputs" not in p.parts and p.name != "_root"}
    files_b = {p.relative_to(b) for p in b.rglob("*") if p.is_file() and "_inputs" not in p.parts and p.name != "_root"}
    bad = sorted(files_a ^ files_b)
    for rel in bad:
        print(f"only in one: {rel}")
    differ = [rel for rel in sorted(files_a & files_b) if normalised(a / rel, a) != normalised(b / rel, b)]
    for rel in differ:
        print(f"differs: {rel}")
    print(f"{len(files_a & files_b)} files compared, {len(differ)} differ, {len(bad)} unmatched")
    return 1 if bad or differ else 0


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "run":
        run(Path(sys.argv[2]).resolve(), sys.argv[3])
    elif len(sys.argv) == 4 and sys.argv[1] == "compare":
        sys.exit(compare(sys.argv[2], sys.argv[3]))
    else:
        sys.exit(__doc__)
