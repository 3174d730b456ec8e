#!/usr/bin/python3
"""Makes media/film.mp4: a drawn face speaking media/guide.wav, its mouth opening with
media/guide_mouth.csv (the dubbing walk-through's film). Needs numpy and the ffmpeg command line.
Run from anywhere: /usr/bin/python3 media/make_film.py"""
import csv
import os
import subprocess
import wave

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
W, H, FPS = 320, 240, 25


def mouth_track(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return np.array([float(r["time"]) for r in rows]), np.array([float(r["mouth_open"]) for r in rows])


def draw(openness, yy, xx):
    img = np.empty((H, W, 3), np.uint8)
    img[:] = (40, 60, 90)                                      # background
    face = ((xx - 160) / 90.0) ** 2 + ((yy - 120) / 105.0) ** 2 <= 1
    img[face] = (235, 200, 160)
    for ex in (125, 195):                                      # eyes
        img[((xx - ex) / 12.0) ** 2 + ((yy - 95) / 8.0) ** 2 <= 1] = (30, 30, 30)
    mouth_h = 2 + 28 * openness                                # the jaw: closed at 0, wide at 1
    img[((xx - 160) / 38.0) ** 2 + ((yy - 168) / mouth_h) ** 2 <= 1] = (120, 20, 30)
    return img


def main():
    guide = os.path.join(HERE, "guide.wav")
    with wave.open(guide) as w:
        seconds = w.getnframes() / w.getframerate()
    times, values = mouth_track(os.path.join(HERE, "guide_mouth.csv"))
    frames = int(round(seconds * FPS))
    yy, xx = np.mgrid[0:H, 0:W]
    out = os.path.join(HERE, "film.mp4")
    ffmpeg = subprocess.Popen(
        ["ffmpeg", "-v", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{W}x{H}", "-r", str(FPS),
         "-i", "-", "-i", guide, "-map", "0:v", "-map", "1:a", "-c:v", "libx264", "-preset", "slow", "-crf", "30",
         "-pix_fmt", "yuv420p", "-c:a", "aac", "-b:a", "48k", "-movflags", "+faststart", "-shortest",
         "-metadata:s:a:0", "language=eng", out], stdin=subprocess.PIPE)
    for k in range(frames):
        # The mouth track's value at the middle of frame k.
        openness = float(np.interp((k + 0.5) / FPS, times, values))
        ffmpeg.stdin.write(draw(openness, yy, xx).tobytes())
    ffmpeg.stdin.close()
    if ffmpeg.wait() != 0:
        raise SystemExit("ffmpeg failed")
    print(out, os.path.getsize(out), "bytes")


if __name__ == "__main__":
    main()
