#!/bin/sh
# Makes the sync/alignment inputs in media/ (design §7):
#   guide.wav          the guide take (espeak-ng, American voice, 160 words/min)
#   dub_take.wav       the same words by another voice at another pace (British, female variant, 125 wpm)
#   guide_mouth.csv    a mouth-open track made for the guide: its smoothed loudness envelope, 0..1, 30 fps
# Run from anywhere: sh media/make_sync_media.sh. Needs espeak-ng, sox and /usr/bin/python3 (numpy).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
text="The quick brown fox jumps over the lazy dog. Then it rests, and waits for the evening bus."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

espeak-ng -v en-us -s 160 -w "$tmp/guide.wav" "$text"
espeak-ng -v en-gb+f3 -s 125 -w "$tmp/dub.wav" "$text"
# 16 kHz mono 16-bit keeps the files small; the dub differs in rate on purpose (22.05 kHz), since
# align must cope with takes at different rates.
sox "$tmp/guide.wav" -r 16000 -c 1 -b 16 "$here/guide.wav"
sox "$tmp/dub.wav" -r 22050 -c 1 -b 16 "$here/dub_take.wav"

/usr/bin/python3 - "$here/guide.wav" "$here/guide_mouth.csv" <<'PY'
import sys, wave
import numpy as np
src, dst = sys.argv[1], sys.argv[2]
with wave.open(src) as w:
    rate = w.getframerate()
    x = np.frombuffer(w.readframes(w.getnframes()), dtype=np.int16).astype(np.float64) / 32768.0
fps = 30.0
frames = int(round(len(x) / rate * fps))
win = int(rate * 0.040)
env = np.zeros(frames)
for k in range(frames):
    c = int(round(k / fps * rate))
    seg = x[max(0, c - win // 2): c + win // 2]
    env[k] = np.sqrt(np.mean(seg ** 2)) if len(seg) else 0.0
env = np.convolve(env, np.ones(3) / 3, mode="same")          # a jaw does not jump
db = 20 * np.log10(env + 1e-9)
top = np.percentile(db, 98)
mouth = np.clip((db - (top - 30.0)) / 30.0, 0.0, 1.0)        # 30 dB below the loudest = closed
with open(dst, "w") as f:
    f.write("time,mouth_open\n")
    for k, v in enumerate(mouth):
        f.write(f"{k / fps:.6f},{v:.4f}\n")
PY
ls -l "$here/guide.wav" "$here/dub_take.wav" "$here/guide_mouth.csv"
