#!/usr/bin/python3
"""Streaming memory: peak resident memory and time of `tfwarp stretch` on a 1-hour 48 kHz
stereo 16-bit WAV (about 690 MB, written to a temporary directory and deleted afterwards),
file to file (default threads, and a thread per core), and standard input to standard output.
Writes section 'speed_stream' of bench/RESULTS.md.

  /usr/bin/python3 bench/stream_memory.py [--tfwarp build/tfwarp] [--minutes 60] [--factor 1.1]

The input is the music-like signal of bench/speed.py (chords, noise, clicks) at 48 kHz, one
minute made once and written 60 times with a different gain and polarity each minute, so the
analysis sees no exact repeats at the joins. Peak RSS: /usr/bin/time's %M (the tool alone, not
this script); CPU = user + sys of the child from wait4 (microseconds). Checks: the output has
exactly round(factor * N) frames, and the stdout run writes the same samples as the file run.
Target (issue 7): peak RSS < 64 MB.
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
                "--threads run %s.\n"
                % (size / 1e6, frames, load0, load1, os.cpu_count() or 0, cores, cores,
                   "the same" if d_file == d_pipe and n_file == n_pipe else "DIFFERENT",
                   "the same" if d_file == d_one and n_file == n_one else "DIFFERENT ones"))
    body.append(report.table(cols, table_rows))
    text = "\n".join(body)
    print(text)
    if not args.no_write:
        report.write_section("speed_stream", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
