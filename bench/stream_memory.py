#!/usr/bin/python3
"""Streaming memory: peak resident memory and time of `tfwarp stretch` on a 1-hour 48 kHz
stereo 16-bit WAV (about 690 MB, written to a temporary directory and deleted afterwards),
file to file (default threads, and a thread per core), and standard input to standard output;
then the same stretch through `tfwarp sync --to REF` (a reference factor x as long) and
`tfwarp align --map-in MAP` (the map 0 -> 0, T -> factor x T), which must write the same
samples, and a full `tfwarp align` of the output back onto the input (its DTW is held whole:
reported, not bounded). Writes section 'speed_stream' of bench/RESULTS.md.

  /usr/bin/python3 bench/stream_memory.py [--tfwarp build/tfwarp] [--minutes 60] [--factor 1.1]

The input is the music-like signal of bench/speed.py (chords, noise, clicks) at 48 kHz, one
minute made once and written 60 times with a different gain and polarity each minute, so the
analysis sees no exact repeats at the joins. Peak RSS: /usr/bin/time's %M (the tool alone, not
this script); CPU = user + sys of the child from wait4 (microseconds). Checks: the output has
exactly round(factor * N) frames, and the stdout run writes the same samples as the file run.
Target: peak RSS < 64 MB.
"""
import argparse
import hashlib
import os
import struct
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report  # noqa: E402
import speed  # noqa: E402

SR = 48000


def wav_header(frames, channels=2, rate=SR, bits=16):
    block = channels * bits // 8
    data = frames * block
    return (b"RIFF" + struct.pack("<I", 36 + data) + b"WAVEfmt " +
            struct.pack("<IHHIIHH", 16, 1, channels, rate, rate * block, block, bits) +
            b"data" + struct.pack("<I", data))


def make_input(path, minutes):
    one = speed.music_like(seconds=60.0, rate=SR)
    frames = len(one) * minutes
    with open(path, "wb") as f:
        f.write(wav_header(frames))
        for k in range(minutes):
            g = (0.6 + 0.4 * ((k * 7) % 10) / 10.0) * (1 if k % 2 == 0 else -1)
            f.write(np.round(np.clip(one * g, -1, 1) * 32767).astype("<i2").tobytes())
    return frames


def write_reference(path, seconds, rate=8000):
    """A silent 8-bit mono WAV of `seconds` (a duration for sync to fit to, 8 bytes a ms)."""
    frames = int(round(seconds * rate))
    with open(path, "wb") as f:
        f.write(wav_header(frames, channels=1, rate=rate, bits=8))
        chunk = bytes([128]) * (1 << 20)
        left = frames
        while left > 0:
            f.write(chunk[:min(left, len(chunk))])
            left -= len(chunk)
    return frames


def data_digest(path):
    """(frames, sha1 of the sample bytes) of a 16-bit stereo WAV, the data chunk found by walking
    the chunks (a WAV from a pipe may carry a placeholder size, so the rest of the file is data)."""
    h = hashlib.sha1()
    with open(path, "rb") as f:
        head = f.read(12)
        assert head[:4] == b"RIFF" and head[8:12] == b"WAVE", path
        while True:
            cid, size = struct.unpack("<4sI", f.read(8))
            if cid == b"data":
                break
            f.seek(size + (size & 1), 1)
        n = 0
        while True:
            b = f.read(1 << 22)
            if not b:
                break
            h.update(b)
            n += len(b)
    return n // 4, h.hexdigest()


def run(argv, stdin=None, stdout=None, tmp="/tmp"):
    tfile = os.path.join(tmp, "time.txt")
    t0 = time.perf_counter()
    p = subprocess.Popen(["/usr/bin/time", "-f", "%M", "-o", tfile] + argv,
                         stdin=stdin, stdout=stdout or subprocess.DEVNULL, stderr=subprocess.PIPE)
    err = p.stderr.read()
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    with open(tfile) as f:
        rss = int(f.read().split()[-1])
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit("failed: %s\n%s" % (" ".join(argv), err.decode(errors="replace")))
    return wall, ru.ru_utime + ru.ru_stime, rss


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tfwarp", default="./build/tfwarp")
    ap.add_argument("--minutes", type=int, default=60)
    ap.add_argument("--factor", type=float, default=1.1)
    ap.add_argument("--tmp", default="/tmp")
    ap.add_argument("--no-write", action="store_true")
    args = ap.parse_args()
    tf = os.path.abspath(args.tfwarp)
    rows = []
    with tempfile.TemporaryDirectory(prefix="tfwarp-stream-", dir=args.tmp) as work:
        inp, out, piped = (os.path.join(work, n) for n in ("in.wav", "out.wav", "piped.wav"))
        t0 = time.perf_counter()
        frames = make_input(inp, args.minutes)
        made = time.perf_counter() - t0
        size = os.path.getsize(inp)
        print("input: %d frames, %.0f MB, made in %.0f s" % (frames, size / 1e6, made), file=sys.stderr)
        want = int(round(args.factor * frames))
        load0 = os.getloadavg()[0]
        wall, cpu, rss = run([tf, "stretch", inp, out, "--factor", "%g" % args.factor], tmp=work)
        n_file, d_file = data_digest(out)
        rows.append(["file -> file", wall, cpu, rss, n_file])
        os.remove(out)
        # The same with a thread per core whatever the load (the default leaves busy cores alone):
        # the memory of sections in flight at once.
        cores = len(os.sched_getaffinity(0))
        wall, cpu, rss = run([tf, "stretch", inp, out, "--factor", "%g" % args.factor, "--threads", str(cores)],
                             tmp=work)
        n_one, d_one = data_digest(out)
        rows.append(["file -> file, --threads %d" % cores, wall, cpu, rss, n_one])
        os.remove(out)
        with open(inp, "rb") as fi, open(piped, "wb") as fo:
            wall, cpu, rss = run([tf, "stretch", "-", "-", "--factor", "%g" % args.factor],
                                 stdin=fi, stdout=fo, tmp=work)
        n_pipe, d_pipe = data_digest(piped)
        rows.append(["stdin -> stdout", wall, cpu, rss, n_pipe])
        os.remove(piped)
        # The same stretch asked for by sync (fit to a reference's duration) and by align (a
        # saved map): the same streaming warp, so the same samples.
        ref, tmap = os.path.join(work, "ref.wav"), os.path.join(work, "map.csv")
        write_reference(ref, args.factor * frames / SR)
        with open(tmap, "w") as f:
            f.write("0,0\n%.9f,%.9f\n" % (frames / SR, args.factor * frames / SR))
        same = {}
        for name, argv in (("sync IN OUT --to REF", [tf, "sync", inp, piped, "--to", ref]),
                           ("align REF IN OUT --map-in MAP", [tf, "align", ref, inp, piped, "--map-in", tmap])):
            wall, cpu, rss = run(argv, tmp=work)
            n, d = data_digest(piped)
            rows.append([name, wall, cpu, rss, n])
            same[name] = n == n_file and d == d_file
            os.remove(piped)
        # A full alignment of the stretched output back onto the input: features stream, the
        # DTW (frames x band) does not.
        wall, cpu, rss = run([tf, "stretch", inp, out, "--factor", "%g" % args.factor], tmp=work)
        wall, cpu, rss = run([tf, "align", inp, out, piped, "--force"], tmp=work)
        n_align, _ = data_digest(piped)
        align_row = [wall, cpu, rss, n_align]
        load1 = os.getloadavg()[0]
    audio_s = frames / SR
    cols = ["run", "output frames (want %d)" % want, "exact length", "wall s", "CPU s (user+sys)",
            "x real time (CPU)", "peak RSS MiB", "< 64 MB"]
    table_rows = []
    for name, wall, cpu, rss, n in rows:
        table_rows.append([name, n, "yes" if n == want else "NO", "%.1f" % wall, "%.1f" % cpu,
                           "%.0f" % (audio_s / cpu), "%.1f" % (rss / 1024.0),
                           "yes" if rss * 1024 < 64e6 else "NO"])
    body = [report.header("Streaming memory: %d min 48 kHz stereo 16-bit WAV, factor %g "
                          "(bench/stream_memory.py)" % (args.minutes, args.factor))]
    body.append("Input %.0f MB (%d frames), made by the script in a temporary directory and deleted "
                "afterwards. One run each; CPU from wait4, peak RSS from /usr/bin/time %%M. "
                "1-minute load average %.1f before, %.1f after (nproc %d). By default tfwarp warps "
                "sections on the cores of its CPU set (%d) that the load average leaves idle (1 at a "
                "load of 2 or more); --threads %d runs that many whatever the load (at most that many "
                "sections in flight). The stdin -> stdout run wrote %s samples as the file run, the "
                "--threads run %s; sync and align --map-in %s.\n"
                % (size / 1e6, frames, load0, load1, os.cpu_count() or 0, cores, cores,
                   "the same" if d_file == d_pipe and n_file == n_pipe else "DIFFERENT",
                   "the same" if d_file == d_one and n_file == n_one else "DIFFERENT ones",
                   "the same" if all(same.values()) else
                   "DIFFERENT ones (%s)" % ", ".join(k for k, v in same.items() if not v)))
    body.append(report.table(cols, table_rows))
    wall, cpu, rss, n_align = align_row
    body.append("\nFull alignment, `tfwarp align IN OUT ALIGNED --force` (the stretched output aligned back "
                "onto the input, %d output frames, want %d): %.1f s wall, %.1f s CPU, peak RSS %.0f MiB. "
                "Both files are read block by block (features, then the warp), but the feature frames "
                "(80 numbers a 10 ms: 40 bands and their slopes) and the banded DTW (frames x the band of +-max-shift) are held whole: "
                "this memory grows with the length (%d minutes here).\n"
                % (n_align, frames, wall, cpu, rss / 1024.0, args.minutes))
    text = "\n".join(body)
    print(text)
    if not args.no_write:
        report.write_section("speed_stream", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
