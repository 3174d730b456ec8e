#!/usr/bin/python3
"""Hostile inputs: what each case of the robustness battery does to tfwarp. Per case: the exit
status, the peak resident memory of the tfwarp process (wait4's ru_maxrss), and what it left
behind: temporaries (.tfw<pid>-*), new files, and inputs that changed. Every input is made
here, in a temporary folder; every run is capped at 2 GB of address space (RLIMIT_AS) and 60 s,
so that a regression shows in the table instead of taking the machine down. Writes section
'hostile' of bench/RESULTS.md.

  /usr/bin/python3 bench/hostile.py [--tfwarp build/tfwarp]

No peer is run: the cases are about tfwarp's own promises (exit 2 with one line, nothing
clobbered, nothing left), which other tools do not make in the same terms.
"""
import argparse
import math
import os
import signal
import struct
import subprocess
import sys
import tempfile
import time

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report  # noqa: E402
import wavio  # noqa: E402

import numpy as np  # noqa: E402

ADDRESS_LIMIT = 2 << 30


def walk_bvh(frames, frame_time="0.0333333"):
    s = ("HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n"
         "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
         "\tJOINT Leg\n\t{\n\t\tOFFSET 0 -1 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
         "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 -1 0\n\t\t}\n\t}\n}\nMOTION\n")
    s += "Frames: %d\nFrame Time: %s\n" % (frames, frame_time)
    rows = []
    for f in range(frames):
        p = 2 * math.pi * f / 30.0
        rows.append("%.5f %.5f 0 %.5f %.5f 0 %.5f %.5f %.5f" % (
            f / 3.0, 90 + 2 * math.sin(2 * p), 5 * math.sin(p), 3 * math.cos(p), 30 * math.sin(p),
            10 * math.cos(p), 2 * math.sin(2 * p)))
    return s + "\n".join(rows) + "\n"


def make_inputs(d):
    t = np.arange(16000) / 16000.0
    tone = 0.3 * np.sin(2 * np.pi * 150 * t) + 0.1 * np.sin(2 * np.pi * 450 * t)
    wavio.write(os.path.join(d, "in.wav"), 16000, tone.astype(np.float32))
    wavio.write(os.path.join(d, "ref.wav"), 16000, np.tile(tone, 2)[:20000].astype(np.float32))
    files = {
        "walk.bvh": walk_bvh(300),
        "fast.bvh": walk_bvh(300, "1e-9"),
        "faster.bvh": walk_bvh(300, "1e-10"),
        "m.csv": "time,a\n" + "".join("%g,%g\n" % (i / 30.0, math.sin(i / 5.0)) for i in range(30)),
        "groups.bvh": '{"all": ["Hips", "Leg"]}\n',
        "self.csv": "stretch,in.wav,self.csv,--factor 2\n",
        "stdout.csv": "stretch,in.wav,-,--factor 2\nstretch,in.wav,-,--factor 1.5\n",
        "o.wav": "the previous output\n",
    }
    for name, text in files.items():
        with open(os.path.join(d, name), "w") as f:
            f.write(text)
    os.symlink("/dev/zero", os.path.join(d, "zero.bvh"))
    os.mkfifo(os.path.join(d, "pipe.csv"))
    for name, data_size in (("lie.wav", 4000000000), ("sox.wav", 0x7ffff000)):
        with open(os.path.join(d, name), "wb") as f:
            f.write(wav_declaring(1000, data_size))
    # A damaged MP3: every 97th byte past the first frames overwritten.
    mp3 = os.path.join(d, "bad.mp3")
    subprocess.run(["ffmpeg", "-loglevel", "quiet", "-f", "lavfi", "-i", "sine=d=3", "-c:a", "libmp3lame", mp3],
                   check=True)
    with open(mp3, "rb") as f:
        data = bytearray(f.read())
    for i in range(200, len(data), 97):
        data[i] = (i * 131 + 7) & 255
    with open(mp3, "wb") as f:
        f.write(data)


def wav_declaring(frames, data_size):
    """A mono 16-bit 8 kHz WAV whose data chunk declares data_size bytes, holding `frames`
    frames of a 150 Hz tone."""
    pcm = (8000 * np.sin(2 * np.pi * 150 * np.arange(frames) / 8000)).astype("<i2").tobytes()
    fmt = struct.pack("<IHHIIHH", 16, 1, 1, 8000, 16000, 2, 16)
    return b"RIFF" + struct.pack("<I", (data_size + 36) & 0xFFFFFFFF) + b"WAVEfmt " + fmt + b"data" + \
        struct.pack("<I", data_size) + pcm


def snapshot(d):
    out = {}
    for name in os.listdir(d):
        p = os.path.join(d, name)
        if os.path.islink(p) or not os.path.isfile(p):
            out[name] = None
        else:
            with open(p, "rb") as f:
                out[name] = f.read()
    return out


def signal_child(parent, sig):
    """Sends sig to the children of process `parent` (tfwarp, under /usr/bin/time)."""
    try:
        with open("/proc/%d/task/%d/children" % (parent, parent)) as f:
            for child in f.read().split():
                os.kill(int(child), sig)
    except OSError:
        pass


def run(tfwarp, d, args, signal_mid_write=None, stdin_name=None, timeout=60):
    """(exit status or -signal, peak RSS in MB) of one run in folder d; signal_mid_write: sent
    to tfwarp once its temporary file appears; stdin_name: a file of d written into its standard
    input through a pipe. Measured by /usr/bin/time (a small parent: a
    child forked from this script would count the script's own memory in its peak), with the
    address-space cap set by prlimit, which execs tfwarp in its own process."""
    with tempfile.NamedTemporaryFile("r") as stats:
        proc = subprocess.Popen(["/usr/bin/time", "-f", "%M %x", "-o", stats.name, "prlimit",
                                 "--as=%d" % ADDRESS_LIMIT, tfwarp] + args,
                                cwd=d, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                stdin=subprocess.PIPE if stdin_name else None)
        if stdin_name:
            with open(os.path.join(d, stdin_name), "rb") as f:
                try:
                    proc.stdin.write(f.read())
                except BrokenPipeError:
                    pass
            proc.stdin.close()
        start = time.time()
        while proc.poll() is None:
            if signal_mid_write is not None and any(n.startswith(".tfw") or ".tmp-" in n for n in os.listdir(d)):
                signal_child(proc.pid, signal_mid_write)
                signal_mid_write = None
            elif time.time() - start > timeout:
                signal_child(proc.pid, signal.SIGKILL)  # a hang (a pipe nobody writes to)
            time.sleep(0.001)
        lines = stats.read().split("\n")
    killed = [ln for ln in lines if ln.startswith("Command terminated by signal")]
    rss_kb, status = lines[-2].split() if lines[-1] == "" else lines[-1].split()
    status = -int(killed[0].split()[-1]) if killed else int(status)
    return status, int(rss_kb) / 1024.0


def leftovers(before, after):
    notes = []
    temps = sorted(n for n in after if n.startswith(".tfw") or ".tmp-" in n)
    if temps:
        notes.append("%d temporar%s" % (len(temps), "y" if len(temps) == 1 else "ies"))
    changed = sorted(n for n in before if n in after and before[n] != after[n])
    if changed:
        notes.append("changed: " + ", ".join(changed))
    new = sorted(n for n in after if n not in before and n not in temps)
    if new:
        notes.append("new: " + ", ".join(n if len(n) < 40 else "a %d-character name" % len(n) for n in new))
    gone = sorted(n for n in before if n not in after)
    if gone:
        notes.append("removed: " + ", ".join("a stale temporary" if n.startswith(".tfw") else n for n in gone))
    return "; ".join(notes) or "none"


CASES = [
    ("motion --report is the input", ["stretch", "walk.bvh", "o.bvh", "--factor", "1.5", "--report", "walk.bvh"]),
    ("--report ./o.wav, OUT o.wav", ["stretch", "in.wav", "o.wav", "--factor", "1.5", "--report", "./o.wav"]),
    ("sync OUT is REF", ["sync", "in.wav", "ref.wav", "--to", "ref.wav"]),
    ("align --retime-motion OUT is GUIDE",
     ["align", "ref.wav", "in.wav", "n.wav", "--retime-motion", "m.csv", "ref.wav"]),
    ("loop OUT is the groups file", ["loop", "walk.bvh", "groups.bvh", "--groups", "groups.bvh"]),
    ("batch job writes its jobs file", ["batch", "self.csv"]),
    ("batch: two jobs write stdout", ["batch", "stdout.csv"]),
    ("BVH linked to /dev/zero", ["info", "zero.bvh"]),
    ("--timemap /dev/zero", ["stretch", "in.wav", "n.wav", "--timemap", "/dev/zero"]),
    ("--timemap: FIFO without a writer", ["stretch", "in.wav", "n.wav", "--timemap", "pipe.csv"]),
    ("Frame Time 1e-9", ["stretch", "fast.bvh", "n.bvh", "--factor", "2"]),
    ("Frame Time 1e-10", ["stretch", "faster.bvh", "n.bvh", "--factor", "2"]),
    ("motion to out.wav", ["stretch", "walk.bvh", "n.wav", "--factor", "1.2"]),
    ("sync motion to o.wav", ["sync", "walk.bvh", "o.wav", "--to", "in.wav"]),
    ("OUT named with 255 characters", ["stretch", "in.wav", "n" * 251 + ".wav", "--factor", "1.5"]),
    ("WAV claiming 4 GB, 1000 frames, by path", ["stretch", "lie.wav", "n.wav", "--factor", "1.5"]),
    ("the same WAV piped to stdin", ["stretch", "-", "n.wav", "--factor", "1.5"], "lie.wav"),
    ("WAV with sox's streaming size, by path", ["stretch", "sox.wav", "n.wav", "--factor", "1.5"]),
    ("damaged MP3", ["stretch", "bad.mp3", "n.wav", "--factor", "1.5"]),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tfwarp", default="build/tfwarp")
    ap.add_argument("--before", help="an earlier tfwarp build, run on the same cases for comparison")
    args = ap.parse_args()
    builds = [os.path.abspath(args.tfwarp)] + ([os.path.abspath(args.before)] if args.before else [])
    results = [measure(b) for b in builds]
    columns = ["case", "exit", "peak RSS (MB)", "leftovers"]
    rows = results[0]
    if args.before:
        columns += ["exit before", "peak RSS before", "leftovers before"]
        rows = [r + b[1:] for r, b in zip(results[0], results[1])]
    body = report.header("Hostile inputs (bench/hostile.py)")
    body += ("\nExit 2 is a one-line error; a negative exit is the signal that ended tfwarp. Leftovers "
             "compare the folder before and after: temporaries, inputs changed, files made (a case "
             "that should fail makes none). A SIGKILL cannot be caught: its temporary stays until the "
             "next run in that folder removes it. Every run is capped at 2 GB of address space and "
             "60 s (the two-hour cycle and plots at 600 s, the 10-hour and 8K cases at 900 s). The plots "
             "draw the whole file (the window marks of curves are of its first 2^22 frames); 839d89a and "
             "before drew only those frames, in the same memory.%s\n\n" % (
                 " \"Before\": the build given by --before, on the same inputs." if args.before else ""))
    body += report.table(columns, rows)
    report.write_section("hostile", body)
    print(body)


def measure(tfwarp):
    """The table's rows (case, exit, peak RSS, leftovers) for one build."""
    rows = []
    with tempfile.TemporaryDirectory() as d:
        make_inputs(d)
        for case in CASES:
            name, argv = case[0], case[1]
            before = snapshot(d)
            status, rss = run(tfwarp, d, argv, stdin_name=case[2] if len(case) > 2 else None)
            after = snapshot(d)
            rows.append((name, status, "%.1f" % rss, leftovers(before, after)))
            for n in after:  # the next case starts from the same inputs
                if n not in before:
                    os.remove(os.path.join(d, n))
            for n, data in before.items():
                if data is not None and after.get(n) != data:
                    with open(os.path.join(d, n), "wb") as f:
                        f.write(data)
        # Signals mid-run and a killed run's temporary, on a long stretch.
        t = np.arange(16000 * 60) / 16000.0
        wavio.write(os.path.join(d, "long.wav"), 16000, (0.3 * np.sin(2 * np.pi * 150 * t)).astype(np.float32))
        long_run = ["stretch", "long.wav", "long_out.ogg", "--factor", "2", "--window", "1024"]
        for sig in (signal.SIGHUP, signal.SIGQUIT, signal.SIGTERM, signal.SIGKILL):
            before = snapshot(d)
            status, rss = run(tfwarp, d, long_run, sig)
            rows.append(("%s during a write" % sig.name, status, "%.1f" % rss, leftovers(before, snapshot(d))))
            for n in os.listdir(d):  # each signal on a clean folder; the killed run's stays
                if sig != signal.SIGKILL and (n.startswith(".tfw") or ".tmp-" in n):
                    os.remove(os.path.join(d, n))
        before = snapshot(d)
        status, rss = run(tfwarp, d, ["stretch", "in.wav", "n2.wav", "--factor", "1.5"])
        rows.append(("next run after the SIGKILL", status, "%.1f" % rss, leftovers(before, snapshot(d))))
        # cycle on two hours of 8 kHz audio (a tone for 10 minutes, sparse after), alone in
        # its folder's snapshot: 115 MB is not worth reading before and after every case.
        os.remove(os.path.join(d, "long.wav"))
        with open(os.path.join(d, "long2h.wav"), "wb") as f:
            f.write(wav_declaring(8000 * 600, 2 * 8000 * 7200))
            f.truncate(44 + 2 * 8000 * 7200)
        status, rss = run(tfwarp, d, ["cycle", "long2h.wav"], timeout=600)
        rows.append(("cycle, 2 h WAV at 8 kHz", status, "%.1f" % rss, "none"))
        for what in ("curves", "tf"):  # the PNG is the output; anything else is left over
            names = set(os.listdir(d))
            status, rss = run(tfwarp, d, ["plot", "long2h.wav", "--png", "p.png", "--what", what], timeout=600)
            made = sorted(set(os.listdir(d)) - names - {"p.png"})
            rows.append(("plot --what %s, 2 h WAV at 8 kHz" % what, status, "%.1f" % rss,
                         ", ".join(made) or "none"))
        os.remove(os.path.join(d, "long2h.wav"))
        rows += long_media_rows(tfwarp, d)
    return rows


def made_besides(d, names, output):
    made = sorted(set(os.listdir(d)) - names - {output})
    return ", ".join(made) or "none"


def long_media_rows(tfwarp, d):
    """A 10-hour MP3 (a 150 Hz tone, 8 kHz mono: the issue's hours at a rate that encodes in a
    minute) plotted; ten minutes of 64 sparse channels previewed (1.2 GB of samples; a preview
    of the 10 hours would spend half an hour writing their AAC track); a 5-second walk
    previewed at 7680x4320."""
    rows = []
    subprocess.run(["ffmpeg", "-loglevel", "quiet", "-y", "-f", "lavfi", "-i", "sine=f=150:r=8000:d=36000",
                    "-ac", "1", "-c:a", "libmp3lame", "-b:a", "8k", os.path.join(d, "long10h.mp3")], check=True)
    channels, frames = 64, 8000 * 600
    with open(os.path.join(d, "wide.wav"), "wb") as f:
        data = frames * channels * 2
        f.write(b"RIFF" + struct.pack("<I", data + 36) + b"WAVEfmt " +
                struct.pack("<IHHIIHH", 16, 1, channels, 8000, 8000 * channels * 2, channels * 2, 16) + b"data" +
                struct.pack("<I", data))
        f.truncate(44 + data)
    with open(os.path.join(d, "walk5.bvh"), "w") as f:
        f.write(walk_bvh(150))
    cases = [
        ("plot --what curves, 10 h MP3", ["plot", "long10h.mp3", "--png", "p.png"], "p.png"),
        ("plot --what tf, 10 h MP3", ["plot", "long10h.mp3", "--png", "p.png", "--what", "tf"], "p.png"),
        ("preview --audio, 10 min x 64 channels WAV (--fps 1, 160x120)",
         ["preview", "v.mp4", "--audio", "wide.wav", "--fps", "1", "--size", "160x120"], "v.mp4"),
        ("preview --size 7680x4320 --fps 5, 5 s walk",
         ["preview", "v.mp4", "--motion", "walk5.bvh", "--size", "7680x4320", "--fps", "5"], "v.mp4"),
    ]
    for name, argv, output in cases:
        names = set(os.listdir(d))
        status, rss = run(tfwarp, d, argv, timeout=900)
        rows.append((name, status, "%.1f" % rss, made_besides(d, names, output)))
        if os.path.exists(os.path.join(d, output)):
            os.remove(os.path.join(d, output))
    return rows


if __name__ == "__main__":
    main()
