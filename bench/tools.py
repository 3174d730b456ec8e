"""The stretchers under test and their exact-length command lines (design.md section 9).

Each tool is (name, argv builder). The builder gets (inp, out, n, m, rate) with n input samples,
m requested output samples, and returns the argv list. r = m / n is output/input duration.
"""
import os
import shutil
import subprocess
import time


def _tempo(n, m):
    return "%.10f" % (n / m)


SS_ENV = "TFWARP_SS_STRETCH"
SS_DEFAULT = os.path.expanduser("~/.cache/signalsmith-anchor/ss-stretch")


def signalsmith_path():
    """The Signalsmith Stretch peer (`ss-stretch IN OUT RATIO`, built outside the repo by
    ../shared/anchors/signalsmith/make.sh): $TFWARP_SS_STRETCH, else ss-stretch on PATH, else
    make.sh's default folder. None when absent."""
    for cand in (os.environ.get(SS_ENV), shutil.which("ss-stretch"), SS_DEFAULT):
        if cand and os.path.isfile(cand) and os.access(cand, os.X_OK):
            return os.path.abspath(cand)
    return None


def tools(tfwarp_path, with_fixed=True, with_signalsmith=True):
    """Ordered list of (name, builder, available, why_not). tfwarp rows first.
    with_signalsmith=False leaves out the WASM-in-Node peer, whose CPU time is not comparable
    with native builds."""
    tf = os.path.abspath(tfwarp_path)
    have_tf = os.path.isfile(tf) and os.access(tf, os.X_OK)
    rows = [
        ("tfwarp", lambda i, o, n, m, sr: [tf, "stretch", i, o, "--length", str(m)],
         have_tf, "missing: %s" % tfwarp_path),
    ]
    if with_fixed:
        rows.append(("tfwarp --window 1024",
                     lambda i, o, n, m, sr: [tf, "stretch", i, o, "--length", str(m),
                                             "--window", "1024"],
                     have_tf, "missing: %s" % tfwarp_path))
    peers = [
        ("Rubber Band R3", "rubberband",
         lambda i, o, n, m, sr: ["rubberband", "-q", "-3", "-D", "%.10f" % (m / sr), i, o]),
        ("Rubber Band R2", "rubberband",
         lambda i, o, n, m, sr: ["rubberband", "-q", "-2", "-D", "%.10f" % (m / sr), i, o]),
        ("SoundTouch", "soundstretch",
         lambda i, o, n, m, sr: ["soundstretch", i, o, "-tempo=%.10f" % (100.0 * (n / m - 1))]),
        ("sox tempo -m", "sox",
         lambda i, o, n, m, sr: ["sox", i, o, "tempo", "-m", _tempo(n, m)]),
        ("sox tempo -s", "sox",
         lambda i, o, n, m, sr: ["sox", i, o, "tempo", "-s", _tempo(n, m)]),
        # -c:a pcm_f32le only picks the output sample format (ffmpeg's WAV default is 16-bit);
        # the filter chain is design section 9's.
        ("ffmpeg atempo", "ffmpeg",
         lambda i, o, n, m, sr: ["ffmpeg", "-nostdin", "-loglevel", "error", "-y", "-i", i,
                                 "-af", "atempo=%s,apad=whole_len=%d,atrim=end_sample=%d"
                                 % (_tempo(n, m), m, m), "-c:a", "pcm_f32le", o]),
    ]
    for name, exe, b in peers:
        rows.append((name, b, shutil.which(exe) is not None, "missing: %s" % exe))
    if with_signalsmith:
        ss = signalsmith_path()
        # RATIO with 12 decimals: ss-stretch writes round(RATIO * n) frames, which is m exactly.
        rows.insert(3 if with_fixed else 2, (
            "Signalsmith Stretch", lambda i, o, n, m, sr: [ss, i, o, "%.12f" % (m / n)],
            ss is not None, "absent: ss-stretch (set $%s, or build it with "
            "../shared/anchors/signalsmith/make.sh)" % SS_ENV))
    return rows


def run_timed(argv, tmpdir):
    """Run argv under /usr/bin/time (so peak RSS is the tool's own, not a fork of this Python
    process). Return (ok, wall_seconds, peak_rss_kib, cpu_seconds user+sys, stderr_tail)."""
    tfile = os.path.join(tmpdir, "time.txt")
    ok, wall, _, err = run(["/usr/bin/time", "-f", "%M %U %S", "-o", tfile] + list(argv))
    rss, cpu = 0, float("nan")
    try:
        with open(tfile) as f:
            last = f.read().strip().splitlines()[-1].split()
        rss, cpu = int(last[0]), float(last[1]) + float(last[2])
    except (OSError, IndexError, ValueError):
        pass
    return ok, wall, rss, cpu, err


def run(argv):
    """Run argv; return (ok, wall_seconds, peak_rss_kib, stderr_tail)."""
    t0 = time.perf_counter()
    p = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    err = p.stderr.read()
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    p.returncode = os.waitstatus_to_exitcode(status)
    p.stderr.close()
    tail = err.decode("utf-8", "replace").strip().splitlines()[-1:] if err else []
    return p.returncode == 0, wall, ru.ru_maxrss, (tail[0] if tail else "")
