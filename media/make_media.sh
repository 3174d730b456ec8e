#!/usr/bin/env bash
# Makes the small inputs tfwarp ships with, all 16-bit mono WAV:
#   voice.wav   a few seconds of English speech (espeak-ng, en-us; 22.05 kHz)
#   clicks.wav  a click train: 12 clicks, one every 0.25 s (44.1 kHz, 3 s)
#   tone.wav    a harmonic tone: 220 Hz with 8 harmonics and slow vibrato (44.1 kHz, 3 s)
# Run from anywhere; writes beside this script. Needs espeak-ng and /usr/bin/python3 (stdlib).
set -euo pipefail
cd "$(dirname "$0")"

espeak-ng -v en-us -s 150 -w voice.wav \
  "The quick brown fox jumps over the lazy dog, and keeps its pitch."

/usr/bin/python3 - <<'PY'
import math, struct, wave

def write(name, rate, samples):
    with wave.open(name, "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(rate)
        w.writeframes(b"".join(struct.pack("<h", max(-32768, min(32767, round(s * 32767))))
                               for s in samples))

rate, seconds = 44100, 3.0
n = int(rate * seconds)

# Clicks: a 2 ms decaying 3 kHz burst every 0.25 s, first at 0.125 s; silence between.
clicks = [0.0] * n
burst = int(0.002 * rate)
for k in range(12):
    start = int((0.125 + 0.25 * k) * rate)
    for i in range(burst):
        clicks[start + i] = 0.8 * math.exp(-i / (0.0004 * rate)) * math.sin(2 * math.pi * 3000 * i / rate)
write("clicks.wav", rate, clicks)

# Tone: f0 = 220 Hz, vibrato +-1 % at 5 Hz, harmonics 1..8 with amplitude 1/h, 20 ms fades.
tone, phase = [], 0.0
norm = sum(1.0 / h for h in range(1, 9))
fade = int(0.02 * rate)
for i in range(n):
    f0 = 220.0 * (1.0 + 0.01 * math.sin(2 * math.pi * 5.0 * i / rate))
    phase += 2 * math.pi * f0 / rate
    env = min(1.0, i / fade, (n - 1 - i) / fade)
    tone.append(0.6 * env * sum(math.sin(h * phase) / h for h in range(1, 9)) / norm)
write("tone.wav", rate, tone)
PY

ls -l voice.wav clicks.wav tone.wav
