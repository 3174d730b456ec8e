#!/usr/bin/env python3
"""A/V sync of a film made from the flash-and-beep test clip: each white flash's first frame and
its 1 kHz beep's onset, read with the ffmpeg command line on the file's own timeline.

    av_sync.py FILM [--audio N]   prints JSON: flashes, beeps (seconds), offsets (flash - beep, ms)

The clip itself is made by `av_sync.py --make OUT.mp4 [--seconds S] [--fps F]`."""
import json
import re
import subprocess
import sys


def _frames(cmd, key):
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    times, values, t = [], [], None
    for line in out.splitlines():
        m = re.search(r"pts_time:([-0-9.e]+)", line)
        if m:
            t = float(m.group(1))
        elif line.startswith(key + "=") and t is not None:
            v = line.split("=", 1)[1]
            times.append(t)
            values.append(float(v) if v not in ("-inf", "inf", "nan") else -200.0)
    return times, values


def flashes(path):
    times, y = _frames(["ffmpeg", "-v", "error", "-copyts", "-i", path, "-map", "0:v:0", "-vf",
                        "scale=32:18,signalstats,metadata=print:key=lavfi.signalstats.YAVG:file=-",
                        "-f", "null", "-"], "lavfi.signalstats.YAVG")
    return [t for i, t in enumerate(times) if y[i] > 128 and (i == 0 or y[i - 1] <= 128)]


def beeps(path, stream=0):
    times, rms = _frames(["ffmpeg", "-v", "error", "-copyts", "-i", path, "-map", f"0:a:{stream}", "-af",
                          "aresample=48000,asetnsamples=n=64:p=0,astats=metadata=1:reset=1,"
                          "ametadata=print:key=lavfi.astats.Overall.RMS_level:file=-",
                          "-f", "null", "-"], "lavfi.astats.Overall.RMS_level")
    onsets, quiet = [], True
    for t, level in zip(times, rms):
        if quiet and level > -30:
            onsets.append(t)
            quiet = False
        elif not quiet and level < -50:
            quiet = True
    return onsets


def measure(path, stream=0):
    f, b = flashes(path), beeps(path, stream)
    offsets = []
    for t in f:
        if b:
            nearest = min(b, key=lambda x: abs(x - t))
            offsets.append(round(1000.0 * (t - nearest), 2))
    return {"flashes": f, "beeps": b, "offsets_ms": offsets}


def make(out, seconds=6, fps=25, extra=()):
    video = (f"color=c=black:s=320x180:r={fps}:d={seconds}[bg];color=c=white:s=320x180:r={fps}:d={seconds}[w];"
             "[bg][w]overlay=enable='lt(mod(t\\,1)\\,%g)'" % (3.0 / fps))
    audio = (f"aevalsrc='if(lt(mod(t\\,1)\\,0.1)\\,0.5*sin(2*PI*1000*t)\\,0)|"
             f"if(lt(mod(t\\,1)\\,0.1)\\,0.5*sin(2*PI*1000*t)\\,0)':s=48000:d={seconds}")
    subprocess.run(["ffmpeg", "-v", "error", "-y", "-f", "lavfi", "-i", video, "-f", "lavfi", "-i", audio,
                    "-c:v", "libx264", "-preset", "veryfast", "-pix_fmt", "yuv420p", "-c:a", "aac",
                    *extra, "-shortest", out], check=True)


if __name__ == "__main__":
    args = sys.argv[1:]
    if args and args[0] == "--make":
        make(args[1], int(args[3]) if "--seconds" in args else 6)
    else:
        stream = int(args[args.index("--audio") + 1]) if "--audio" in args else 0
        print(json.dumps(measure(args[0], stream)))
