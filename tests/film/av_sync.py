#!/usr/bin/env python3
"""A/V sync of a film made from the flash-and-beep test clip: each white flash's first frame and
its 1 kHz beep's onset, read with the ffmpeg command line on the file's own timeline.

    av_sync.py FILM [--audio N]   prints JSON: flashes, beeps (seconds), offsets (flash - beep, ms)

The clip itself is made by `av_sync.py --make OUT.mp4 [--seconds S] [--fps F] [--phase S] [--vfr]
[--rotate DEG] [--audio-streams N]`."""
import json
import os
import re
import statistics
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


def make(out, seconds=6, fps=25, phase=0.0, vfr=False, rotate=None, audio_streams=1, size="320x180",
         background="black"):
    """Flash (3 frames) and beep (0.1 s) together every second. With `phase` the picture starts
    `phase` seconds after the audio (a non-zero start time: an MP4 edit list), still in sync;
    `vfr` drops every fifth frame but the flashes' (a variable frame rate); `rotate` tags the
    picture's rotation; `audio_streams` copies of the audio. `background` is "black" (flat) or
    "testsrc2" (lavfi's moving test pattern, its luma scaled to 60 % so that only the white
    flashes cross the detector's threshold): a textured, moving picture gives x264 the work a
    real film would."""
    if background == "testsrc2":
        bg = f"testsrc2=s={size}:r={fps}:d={seconds},lutyuv=y=val*3/5[bg];"
    else:
        bg = f"color=c={background}:s={size}:r={fps}:d={seconds}[bg];"
    video = (bg + f"color=c=white:s={size}:r={fps}:d={seconds}[w];"
             "[bg][w]overlay=enable='lt(mod(t\\,1)\\,%g)'" % (3.0 / fps))
    if vfr:
        video += ",select='not(eq(mod(n\\,5)\\,2))'"
    beep = "if(lt(mod(t-%g\\,1)\\,0.1)*gte(t\\,%g)\\,0.5*sin(2*PI*1000*t)\\,0)" % (phase, phase)
    base = out + ".parts"
    run = ["ffmpeg", "-v", "error", "-y"]
    subprocess.run(run + ["-f", "lavfi", "-i", video, "-c:v", "libx264", "-preset", "veryfast", "-pix_fmt",
                          "yuv420p"] + (["-vsync", "vfr"] if vfr else []) + [base + ".v.mp4"], check=True)
    subprocess.run(run + ["-f", "lavfi", "-i", f"aevalsrc='{beep}|{beep}':s=48000:d={seconds + phase}", "-c:a",
                          "aac", base + ".a.m4a"], check=True)
    cmd = run + (["-itsoffset", str(phase)] if phase else []) + ["-i", base + ".v.mp4", "-i", base + ".a.m4a",
                                                                   "-map", "0:v"]
    cmd += ["-map", "1:a"] * audio_streams + ["-c", "copy"]
    if rotate is not None:
        cmd += ["-metadata:s:v:0", f"rotate={rotate}"]
    subprocess.run(cmd + [out], check=True)
    for part in (base + ".v.mp4", base + ".a.m4a"):
        os.remove(part)


def summary(m):
    offsets = sorted(abs(x) for x in m["offsets_ms"])
    m["median_abs_ms"] = statistics.median(offsets) if offsets else None
    m["max_abs_ms"] = offsets[-1] if offsets else None
    return m


def main(args):
    if args and args[0] == "--make":
        opts = {"seconds": 6, "fps": 25, "phase": 0.0, "vfr": False, "rotate": None, "audio_streams": 1,
                "size": "320x180", "background": "black"}
        i = 2
        while i < len(args):
            key = args[i].lstrip("-").replace("-", "_")
            if key == "vfr":
                opts["vfr"] = True
                i += 1
                continue
            opts[key] = type(opts[key])(args[i + 1]) if opts[key] is not None else int(args[i + 1])
            i += 2
        make(args[1], **opts)
    else:
        stream = int(args[args.index("--audio") + 1]) if "--audio" in args else 0
        print(json.dumps(summary(measure(args[0], stream))))


if __name__ == "__main__":
    main(sys.argv[1:])
