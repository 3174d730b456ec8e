#!/usr/bin/python3
"""Real-music corpus built from Debian packages, kept outside the repo.

Makes, in a cache folder ($TFWARP_CORPUS, else bench/out/corpus, which git ignores):
  - MIDI songs written here (a small Standard MIDI File writer) and rendered by `fluidsynth`
    with fluid-soundfont-gm's FluidR3_GM.sf2: piano, strings, band with and without drums;
  - drum patterns mixed from real recorded hits: hydrogen-data kits (GMRockKit, TR808, ...)
    and freepats' GUS patches (read here);
  - recorded speech found in installed packages (alsa-utils' announcements) and espeak-ng;
  - beat-test pieces (beat_*.wav, 80-160 BPM, several instruments, some with a tempo change or
    a quiet intro) with beats.json: the true tempo map and beat times of each;
  - manifest.json: every file, its kind ("music", "drums", "speech", "beat") and what it is.

All audio is mono 44.1 kHz 32-bit PCM WAV (bench/wavio.py). A file already present with the
same recipe version is kept, so a second run is fast.

  /usr/bin/python3 bench/music_corpus.py [--out DIR] [--force] [--list]

Other scripts call corpus_dir() / ensure() / entries(kind).
"""
import argparse
import json
import os
import struct
import subprocess
import sys
import tempfile

import numpy as np
import scipy.signal

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import wavio  # noqa: E402

SR = 44100
VERSION = 1
ENV = "TFWARP_CORPUS"
SF2 = "/usr/share/sounds/sf2/FluidR3_GM.sf2"
KITS = "/usr/share/hydrogen/data/drumkits"
FREEPATS = "/usr/share/midi/freepats/Drum_000"
ALSA = "/usr/share/sounds/alsa"
PPQ = 480


def corpus_dir(override=None):
    d = override or os.environ.get(ENV) or os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "out", "corpus")
    os.makedirs(d, exist_ok=True)
    return d


# ---------------------------------------------------------------- Standard MIDI File writer

def _vlq(n):
    out = [n & 0x7F]
    n >>= 7
    while n:
        out.append(0x80 | (n & 0x7F))
        n >>= 7
    return bytes(reversed(out))


class Score:
    """Notes and controller events per channel, plus a tempo map, at PPQ ticks per beat."""

    def __init__(self, bpm):
        self.tempo = [(0, float(bpm))]
        self.events = {}

    def set_tempo(self, beat, bpm):
        self.tempo.append((int(round(beat * PPQ)), float(bpm)))

    def program(self, ch, prog, volume=100, pan=64):
        ev = self.events.setdefault(ch, [])
        ev += [(0, 0, bytes([0xC0 | ch, prog])), (0, 0, bytes([0xB0 | ch, 7, volume])),
               (0, 0, bytes([0xB0 | ch, 10, pan]))]

    def cc(self, ch, beat, num, val):
        self.events.setdefault(ch, []).append((int(round(beat * PPQ)), 1, bytes(
            [0xB0 | ch, num, int(val)])))

    def note(self, ch, beat, dur, key, vel):
        t0, t1 = int(round(beat * PPQ)), int(round((beat + dur) * PPQ))
        ev = self.events.setdefault(ch, [])
        ev.append((t0, 2, bytes([0x90 | ch, key, max(1, min(127, int(vel)))])))
        ev.append((max(t0 + 1, t1), 0, bytes([0x80 | ch, key, 0])))

    def seconds(self, beat):
        """Time in seconds of a beat position under the tempo map."""
        tick = beat * PPQ
        tempo = sorted(self.tempo)
        t, last_tick, bpm = 0.0, 0, tempo[0][1]
        for tk, b in tempo[1:]:
            if tk >= tick:
                break
            t += (tk - last_tick) / PPQ * 60.0 / bpm
            last_tick, bpm = tk, b
        return t + (tick - last_tick) / PPQ * 60.0 / bpm

    def write(self, path, end_beat):
        def track(evs):
            evs = sorted(evs, key=lambda e: (e[0], e[1]))
            body, now = b"", 0
            for tk, _, msg in evs:
                body += _vlq(tk - now) + msg
                now = tk
            body += _vlq(max(0, int(end_beat * PPQ) - now)) + b"\xff\x2f\x00"
            return b"MTrk" + struct.pack(">I", len(body)) + body
        tempo = [(tk, 0, b"\xff\x51\x03" + struct.pack(">I", int(round(6e7 / b)))[1:])
                 for tk, b in sorted(self.tempo)]
        tracks = [track(tempo)] + [track(ev) for _, ev in sorted(self.events.items())]
        with open(path, "wb") as f:
            f.write(b"MThd" + struct.pack(">IHHH", 6, 1, len(tracks), PPQ) + b"".join(tracks))


def render_midi(mid, wav, gain=0.5):
    """fluidsynth, fast render to a file, at 44.1 kHz; returns mono float."""
    subprocess.run(["fluidsynth", "-ni", "-q", "-g", str(gain), "-r", str(SR), "-F", wav, SF2,
                    mid], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    rate, x = wavio.read(wav)
    assert rate == SR
    return x.mean(axis=1)


# ---------------------------------------------------------------- music, in GM terms

PROGRESSIONS = {
    "pop": [(60, "maj"), (57, "min"), (53, "maj"), (55, "maj")],  # C Am F G
    "minor": [(57, "min"), (53, "maj"), (48, "maj"), (55, "maj")],  # Am F C G
    "jazz": [(62, "min7"), (55, "dom7"), (60, "maj7"), (57, "min7")],  # Dm7 G7 Cmaj7 Am7
}
QUALITY = {"maj": (0, 4, 7), "min": (0, 3, 7), "maj7": (0, 4, 7, 11), "min7": (0, 3, 7, 10),
           "dom7": (0, 4, 7, 10)}


def chord(root, q):
    return [root + i for i in QUALITY[q]]


def scale_of(root, q):
    minor = q.startswith("min")
    steps = (0, 2, 3, 5, 7, 8, 10) if minor else (0, 2, 4, 5, 7, 9, 11)
    return [root + 12 * o + s for o in (0, 1, 2) for s in steps]


def melody(sc, rng, beat0, bars, ch, prog_chords, step=0.5, vel=90, base=72, legato=0.95):
    """A stepwise random melody over the chords, one note per `step` beats, rests sometimes."""
    idx = 7
    b = beat0
    while b < beat0 + 4 * bars - 1e-9:
        root, q = prog_chords[int((b - beat0) // 4) % len(prog_chords)]
        pool = sorted(set(n for n in scale_of(root % 12 + base - 12, q)))
        idx = int(np.clip(idx + rng.choice([-2, -1, -1, 0, 1, 1, 2]), 0, len(pool) - 1))
        dur = step * rng.choice([1, 1, 1, 2])
        if rng.random() > 0.12:
            sc.note(ch, b, dur * legato, pool[idx], vel + rng.integers(-12, 8))
        b += dur


def drums_gm(sc, beat0, bars, style="rock", vel=100, fill_every=4):
    ch = 9
    for bar in range(bars):
        t = beat0 + 4 * bar
        if bar == 0:
            sc.note(ch, t, 0.5, 49, vel)
        for e in range(8):
            hat = 42 if style != "jazz" else 51
            sc.note(ch, t + e / 2, 0.25, hat, vel * (0.8 if e % 2 else 0.65))
        kicks = {"rock": (0, 2, 2.5), "funk": (0, 1.75, 2.5), "jazz": (0, 2),
                 "half": (0,)}[style]
        for k in kicks:
            sc.note(ch, t + k, 0.25, 36, vel)
        snares = (2,) if style == "half" else (1, 3)
        for s in snares:
            sc.note(ch, t + s, 0.25, 38 if style != "jazz" else 37, vel * 0.9)
        if fill_every and bar % fill_every == fill_every - 1:
            for i, tom in enumerate((50, 48, 45, 43)):
                sc.note(ch, t + 3 + i / 4, 0.25, tom, vel * 0.85)


def bass_line(sc, ch, beat0, bars, prog, rng, pattern=(0, 1, 2, 3), octave=-2):
    for bar in range(bars):
        root, q = prog[bar % len(prog)]
        tones = chord(root + 12 * octave, q)
        for i, p in enumerate(pattern):
            key = tones[0] if i == 0 else tones[rng.integers(0, len(tones))]
            sc.note(ch, beat0 + 4 * bar + p, 0.9, key, 95 + rng.integers(-10, 10))


def comp(sc, ch, beat0, bars, prog, rhythm, vel=70, dur=0.45, octave=0):
    for bar in range(bars):
        root, q = prog[bar % len(prog)]
        for p in rhythm:
            for key in chord(root + 12 * octave, q):
                sc.note(ch, beat0 + 4 * bar + p, dur, key, vel)


def pad(sc, ch, beat0, bars, prog, vel=60, octave=0):
    for bar in range(bars):
        root, q = prog[bar % len(prog)]
        for key in chord(root + 12 * octave, q):
            sc.note(ch, beat0 + 4 * bar, 3.98, key, vel)


def arpeggio(sc, ch, beat0, bars, prog, rng, step=0.25, vel=70, octave=0):
    for bar in range(bars):
        root, q = prog[bar % len(prog)]
        tones = chord(root + 12 * octave, q)
        tones = tones + [t + 12 for t in tones]
        n = int(round(4 / step))
        for i in range(n):
            k = tones[i % len(tones)] if i % 8 < 4 else tones[-1 - (i % len(tones))]
            sc.note(ch, beat0 + 4 * bar + i * step, step * 2.5, k, vel + rng.integers(-8, 8))


# ---------------------------------------------------------------- songs

def song_piano(rng):
    """Solo piano, 92 BPM: left-hand arpeggios and a right-hand melody (sustained, no drums)."""
    sc, prog = Score(92), PROGRESSIONS["pop"]
    sc.program(0, 0)
    arpeggio(sc, 0, 0, 6, prog, rng, step=0.5, vel=60, octave=-1)
    melody(sc, rng, 0, 6, 0, prog, step=0.5, vel=85)
    return sc, 24


def song_piano_jazz(rng):
    """Jazz piano trio without drums, 112 BPM: comped seventh chords, walking acoustic bass."""
    sc, prog = Score(112), PROGRESSIONS["jazz"]
    sc.program(0, 0)
    sc.program(1, 32)
    comp(sc, 0, 0, 8, prog, (0.0, 1.5, 2.5), vel=62, dur=0.6)
    melody(sc, rng, 0, 8, 0, prog, step=0.5, vel=80, base=74)
    bass_line(sc, 1, 0, 8, prog, rng)
    return sc, 32


def song_strings(rng):
    """String ensemble and a solo violin, 66 BPM: long sustained chords (no drums)."""
    sc, prog = Score(66), PROGRESSIONS["minor"]
    sc.program(0, 48, volume=90)
    sc.program(1, 40)
    sc.program(2, 42, volume=90)
    pad(sc, 0, 0, 4, prog, vel=70)
    for bar in range(4):
        root, q = prog[bar]
        sc.note(2, 4 * bar, 3.98, chord(root - 24, q)[0], 75)
    melody(sc, rng, 0, 4, 1, prog, step=1.0, vel=85, base=76, legato=1.0)
    return sc, 16


def song_band_rock(rng):
    """Band with drums, 120 BPM: rock kit, finger bass, overdriven guitar chords, organ pad."""
    sc, prog = Score(120), PROGRESSIONS["pop"]
    sc.program(0, 29, volume=80)
    sc.program(1, 33)
    sc.program(2, 16, volume=70)
    comp(sc, 0, 0, 8, prog, (0, 1, 1.5, 2.5, 3), vel=80, dur=0.4, octave=-1)
    bass_line(sc, 1, 0, 8, prog, rng, pattern=(0, 1, 2, 2.5, 3))
    pad(sc, 2, 0, 8, prog, vel=55)
    drums_gm(sc, 0, 8, "rock")
    return sc, 32


def song_band_funk(rng):
    """Band with drums, 100 BPM: funk kit, slap bass, clavinet, brass stabs, saxophone lead."""
    sc, prog = Score(100), PROGRESSIONS["minor"]
    sc.program(0, 7, volume=80)
    sc.program(1, 36)
    sc.program(2, 61, volume=80)
    sc.program(3, 65)
    comp(sc, 0, 0, 6, prog, (0.5, 1.25, 2.5, 3.25), vel=75, dur=0.2)
    bass_line(sc, 1, 0, 6, prog, rng, pattern=(0, 0.75, 1.5, 2, 2.75, 3.5))
    comp(sc, 2, 0, 6, prog, (1.5,), vel=85, dur=0.3)
    melody(sc, rng, 0, 6, 3, prog, step=0.5, vel=90, base=67)
    drums_gm(sc, 0, 6, "funk")
    return sc, 24


def song_band_ballad(rng):
    """Ballad without drums, 76 BPM: nylon guitar arpeggios, electric piano, flute, fretless bass."""
    sc, prog = Score(76), PROGRESSIONS["pop"]
    sc.program(0, 24)
    sc.program(1, 4, volume=75)
    sc.program(2, 73)
    sc.program(3, 35)
    arpeggio(sc, 0, 0, 5, prog, rng, step=0.5, vel=70, octave=-1)
    pad(sc, 1, 0, 5, prog, vel=50)
    melody(sc, rng, 0, 5, 2, prog, step=1.0, vel=80, base=79, legato=1.0)
    bass_line(sc, 3, 0, 5, prog, rng, pattern=(0, 2))
    return sc, 20


def song_choir_brass(rng):
    """Choir and brass section with timpani-like low strings, 84 BPM, no drums."""
    sc, prog = Score(84), PROGRESSIONS["minor"]
    sc.program(0, 52, volume=90)
    sc.program(1, 61, volume=90)
    sc.program(2, 47)
    pad(sc, 0, 0, 5, prog, vel=70)
    comp(sc, 1, 0, 5, prog, (0, 2.5), vel=80, dur=1.2, octave=-1)
    for bar in range(5):
        root = prog[bar % 4][0]
        for b in (0, 1, 2, 3):
            sc.note(2, 4 * bar + b, 0.5, root - 24, 90 if b == 0 else 70)
    return sc, 20


SONGS = [("piano", song_piano), ("piano_jazz_bass", song_piano_jazz),
         ("strings", song_strings), ("band_rock_drums", song_band_rock),
         ("band_funk_drums", song_band_funk), ("band_ballad", song_band_ballad),
         ("choir_brass", song_choir_brass)]


# ---------------------------------------------------------------- recorded drum hits

def load_any(path):
    """Any audio file sox reads (wav, flac, aiff), as mono float at 44.1 kHz."""
    with tempfile.TemporaryDirectory() as t:
        out = os.path.join(t, "x.wav")
        subprocess.run(["sox", path, "-r", str(SR), "-c", "1", "-b", "32", "-e", "signed", out],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        return wavio.read(out)[1][:, 0]


def load_gus_patch(path):
    """First sample of a GUS .pat (freepats): 129-byte header, 63-byte instrument, 47-byte
    layer, 96-byte sample header, then the data (mode bit 0: 16-bit, bit 1: unsigned)."""
    with open(path, "rb") as f:
        d = f.read()
    if not d.startswith(b"GF1PATCH"):
        raise OSError("not a GUS patch: %s" % path)
    h = 129 + 63 + 47
    length, = struct.unpack_from("<I", d, h + 8)
    rate, = struct.unpack_from("<H", d, h + 20)
    mode = d[h + 55]
    raw = d[h + 96:h + 96 + length]
    if mode & 1:
        x = np.frombuffer(raw[:len(raw) // 2 * 2], dtype="<u2" if mode & 2 else "<i2")
        x = x.astype(np.float64) - (32768 if mode & 2 else 0)
        x /= 32768.0
    else:
        x = np.frombuffer(raw, dtype=np.uint8 if mode & 2 else np.int8).astype(np.float64)
        x = (x - (128 if mode & 2 else 0)) / 128.0
    g = np.gcd(int(rate), SR)
    return scipy.signal.resample_poly(x, SR // g, int(rate) // g)


DRUM_KITS = {
    "GMRockKit": {"kick": "Kick-Hard.wav", "snare": "Snare-Hard.wav",
                  "hat": "HatClosed-Med.wav", "open": "HatOpen-Med.wav",
                  "crash": "Crash-Med.wav", "tom": "Tom-Hi-Hard.wav"},
    "TR808EmulationKit": {"kick": "808_Kick_Long.flac", "snare": "808_Snare_1.flac",
                          "hat": "808_Hat_Closed.flac", "open": "808_Hat_Open.flac",
                          "crash": "808_Cymbal.flac", "tom": "808_Tom_Mid.flac"},
    "VariBreaks": {"kick": "VP Kick 1.flac", "snare": "VP Snare 1.flac",
                   "hat": "VP Hat 1 Cl.flac", "open": "VP Hat 1 Op.flac",
                   "crash": "VP Hat 2 Cl.flac", "tom": "VP Tom Mid.flac"},
    "freepats": {"kick": "035_Kick_1.pat", "snare": "038_Snare_1.pat",
                 "hat": "042_Hi-Hat_Closed.pat", "open": "046_Hi-Hat_Open.pat",
                 "crash": "049_Cymbal_Crash_1.pat", "tom": "047_Tom_Mid_1.pat"},
}


def kit_samples(kit):
    out = {}
    for role, name in DRUM_KITS[kit].items():
        if kit == "freepats":
            out[role] = load_gus_patch(os.path.join(FREEPATS, name))
        else:
            p = os.path.join(KITS, kit, name)
            if not os.path.exists(p):  # some kits name a hit differently: take the first match
                cand = sorted(f for f in os.listdir(os.path.join(KITS, kit))
                              if role.lower() in f.lower())
                if not cand:
                    continue
                p = os.path.join(KITS, kit, cand[0])
            out[role] = load_any(p)
    return out


def drum_pattern(kit, bpm, bars, rng, swing=0.0, seconds=None):
    """A 4/4 groove from recorded hits with human timing (+-4 ms) and velocity; returns
    (mono float, beat times)."""
    s = kit_samples(kit)
    beat = 60.0 / bpm
    n = int((seconds or bars * 4 * beat + 1.5) * SR)
    x = np.zeros(n)

    def put(role, t, g):
        if role not in s:
            return
        i = int(round((t + rng.normal(0, 0.002)) * SR))
        if i < 0 or i >= n:
            return
        k = min(len(s[role]), n - i)
        x[i:i + k] += g * (1 + 0.1 * rng.normal()) * s[role][:k]
    for b in range(bars):
        t0 = b * 4 * beat
        if b % 4 == 0:
            put("crash", t0, 0.5)
        for e in range(8):
            off = swing * beat / 2 if e % 2 else 0.0
            put("open" if e == 7 and b % 2 else "hat", t0 + e * beat / 2 + off, 0.45)
        for q in (0, 2, 2.5) if b % 2 == 0 else (0, 1.5, 2.5):
            put("kick", t0 + q * beat, 0.9)
        for q in (1, 3):
            put("snare", t0 + q * beat, 0.8)
        if b % 4 == 3:
            for i in range(4):
                put("tom", t0 + (3 + i / 4) * beat, 0.6)
    beats = [i * beat for i in range(bars * 4)]
    return x, beats


# ---------------------------------------------------------------- beat-test pieces

def beat_piece(rng, bpm, bars, style, instruments, intro_bars=0, change=None, ramp=None):
    """A band piece for beat tracking. intro_bars: a quiet pad-only intro (velocity ~25) before
    the band enters. change=(bar, bpm): a step tempo change; ramp=(bar0, bar1, bpm1): a linear
    tempo ramp, one tempo event per beat. Returns (score, end beat, segments)."""
    sc = Score(bpm)
    prog = PROGRESSIONS["pop" if style != "jazz" else "jazz"]
    chans = {"piano": (0, 0), "bass": (1, 33), "strings": (2, 48), "guitar": (3, 27),
             "organ": (4, 16), "sax": (5, 65), "epiano": (6, 4)}
    for name in instruments:
        ch, prog_no = chans[name]
        sc.program(ch, prog_no, volume=85)
    total = intro_bars + bars
    if intro_bars:
        pad(sc, chans["strings"][0] if "strings" in instruments else 0, 0, intro_bars, prog,
            vel=25)
        if "strings" not in instruments:
            sc.program(0, 0, volume=85)
    b0 = 4 * intro_bars
    for name in instruments:
        ch = chans[name][0]
        if name == "bass":
            bass_line(sc, ch, b0, bars, prog, rng, pattern=(0, 1, 2, 3))
        elif name in ("piano", "epiano"):
            comp(sc, ch, b0, bars, prog, (0, 1, 2, 3), vel=65, dur=0.4)
        elif name == "guitar":
            comp(sc, ch, b0, bars, prog, (0.5, 1.5, 2.5, 3.5), vel=70, dur=0.3, octave=-1)
        elif name in ("strings", "organ"):
            pad(sc, ch, b0, bars, prog, vel=55)
        elif name == "sax":
            melody(sc, rng, b0, bars, ch, prog, step=0.5, vel=85, base=67)
    drums_gm(sc, b0, bars, style, vel=100)
    segments = [{"beat": 0, "bpm": bpm}]
    if change:
        sc.set_tempo(4 * change[0], change[1])
        segments.append({"beat": 4 * change[0], "bpm": change[1]})
    if ramp:
        bar0, bar1, bpm1 = ramp
        n = 4 * (bar1 - bar0)
        for i in range(n + 1):
            b = bpm + (bpm1 - bpm) * i / n
            sc.set_tempo(4 * bar0 + i, b)
        segments.append({"beat": 4 * bar0, "bpm": bpm, "ramp_to_beat": 4 * bar1,
                         "ramp_to_bpm": bpm1})
    return sc, 4 * total, segments


BEAT_PIECES = [
    # name, bpm, bars, style, instruments, intro bars, step change, ramp
    ("beat_080_piano_bass_half", 80, 8, "half", ("piano", "bass"), 0, None, None),
    ("beat_096_intro_band", 96, 10, "rock", ("bass", "guitar", "strings"), 4, None, None),
    ("beat_120_band_rock", 120, 12, "rock", ("bass", "guitar", "organ", "sax"), 0, None, None),
    ("beat_100to132_step_funk", 100, 12, "funk", ("bass", "epiano", "sax"), 0, (6, 132), None),
    ("beat_140to112_step_intro", 140, 12, "rock", ("bass", "piano", "strings"), 2, (8, 112),
     None),
    ("beat_090to110_ramp_jazz", 90, 12, "jazz", ("bass", "piano", "sax"), 0, None, (4, 8, 110)),
    ("beat_160_band_fast", 160, 16, "rock", ("bass", "guitar", "organ"), 0, None, None),
]


# ---------------------------------------------------------------- speech

def alsa_speech():
    """The eight ALSA channel announcements (recorded speech, 48 kHz), joined with 0.3 s gaps."""
    files = ("Front_Center.wav", "Front_Left.wav", "Front_Right.wav", "Rear_Center.wav",
             "Rear_Left.wav", "Rear_Right.wav", "Side_Left.wav", "Side_Right.wav")
    gap = np.zeros(int(0.3 * SR))
    parts = []
    for f in files:
        parts += [load_any(os.path.join(ALSA, f)), gap]
    return np.concatenate(parts)


ESPEAK = ("The quick brown fox jumps over the lazy dog. Time stretching should keep every "
          "consonant crisp, every vowel steady, and the rhythm of the sentence intact.")


def espeak_speech(voice):
    with tempfile.TemporaryDirectory() as t:
        p = os.path.join(t, "e.wav")
        subprocess.run(["espeak-ng", "-w", p, "-v", voice, ESPEAK], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        return load_any(p)


# ---------------------------------------------------------------- the corpus

def _normalise(x, peak=0.89):
    m = np.abs(x).max()
    return x * (peak / m) if m > 0 else x


def _trim_silence(x, thresh=1e-4, keep=0.05):
    nz = np.nonzero(np.abs(x) > thresh)[0]
    if not len(nz):
        return x
    return x[:min(len(x), nz[-1] + int(keep * SR))]


def build(out, force=False, log=print):
    """Make every missing file; return the manifest (list of dicts)."""
    stamp = os.path.join(out, "manifest.json")
    old = {}
    if os.path.exists(stamp) and not force:
        with open(stamp) as f:
            m = json.load(f)
        if m.get("version") == VERSION:
            old = {e["file"]: e for e in m["files"]}
    manifest, beats = [], {}
    work = tempfile.TemporaryDirectory(prefix="tfwarp-corpus-")

    def emit(name, kind, desc, make, extra=None):
        path = os.path.join(out, name + ".wav")
        if name + ".wav" in old and os.path.exists(path):
            manifest.append(old[name + ".wav"])
            return
        try:
            x = make()
        except (OSError, subprocess.CalledProcessError) as e:
            log("skip %s: %s" % (name, e))
            return
        x = _normalise(_trim_silence(x))
        wavio.write(path, SR, x[:, None])
        e = {"file": name + ".wav", "kind": kind, "what": desc, "seconds": round(len(x) / SR, 3)}
        e.update(extra or {})
        manifest.append(e)
        log("made %s (%.1f s)" % (name, len(x) / SR))

    def midi_song(name, fn, seed):
        def make():
            sc, end = fn(np.random.default_rng(seed))
            mid = os.path.join(work.name, name + ".mid")
            sc.write(mid, end + 4)
            return render_midi(mid, os.path.join(work.name, name + ".wav"))
        return make

    for i, (name, fn) in enumerate(SONGS):
        emit("music_" + name, "music", "fluidsynth FluidR3_GM: " + fn.__doc__.strip(),
             midi_song(name, fn, 100 + i))
    for i, (kit, bpm, bars, swing) in enumerate((("GMRockKit", 110, 6, 0.0),
                                                  ("TR808EmulationKit", 92, 6, 0.15),
                                                  ("VariBreaks", 126, 8, 0.0),
                                                  ("freepats", 100, 6, 0.0))):
        src = "freepats GUS patches" if kit == "freepats" else "hydrogen-data " + kit
        emit("drums_%s_%d" % (kit.lower(), bpm), "drums",
             "recorded hits (%s), %d BPM 4/4 groove, human timing" % (src, bpm),
             lambda kit=kit, bpm=bpm, bars=bars, swing=swing, i=i: drum_pattern(
                 kit, bpm, bars, np.random.default_rng(200 + i), swing)[0])

    def band_over_kit():
        # Pitched instruments from fluidsynth under recorded GMRockKit drums, on one grid.
        sc = Score(104)
        prog = PROGRESSIONS["pop"]
        sc.program(0, 0)
        sc.program(1, 33)
        rng = np.random.default_rng(300)
        comp(sc, 0, 0, 6, prog, (0, 1.5, 2.5), vel=70, dur=0.8)
        bass_line(sc, 1, 0, 6, prog, rng)
        mid = os.path.join(work.name, "mix.mid")
        sc.write(mid, 28)
        inst = render_midi(mid, os.path.join(work.name, "mix.wav"))
        dr = drum_pattern("GMRockKit", 104, 6, rng, seconds=len(inst) / SR + 0.1)[0][:len(inst)]
        return 0.6 * inst / np.abs(inst).max() + 0.5 * dr / np.abs(dr).max()
    emit("music_piano_bass_over_gmrockkit", "music",
         "fluidsynth piano and bass mixed with recorded GMRockKit drums, 104 BPM", band_over_kit)
    emit("speech_alsa", "speech", "alsa-utils' recorded channel announcements (48 kHz, "
         "resampled)", alsa_speech)
    for voice in ("en-us", "en-gb+f3"):
        emit("speech_espeak_" + voice.replace("+", "_").replace("-", ""), "speech",
             "espeak-ng -v %s (formant synthesis, 22.05 kHz resampled)" % voice,
             lambda voice=voice: espeak_speech(voice))

    for i, (name, bpm, bars, style, inst, intro, change, ramp) in enumerate(BEAT_PIECES):
        rng = np.random.default_rng(400 + i)
        sc, end, segs = beat_piece(rng, bpm, bars, style, inst, intro, change, ramp)
        times = [round(sc.seconds(b), 6) for b in range(end)]
        info = {"bpm_start": bpm, "tempo_segments": segs, "beats": times,
                "downbeats": times[::4], "intro_end": round(sc.seconds(4 * intro), 6),
                "quiet_intro": bool(intro), "instruments": list(inst) + ["drums"],
                "meter": "4/4"}
        beats[name + ".wav"] = info

        def make(sc=sc, end=end, name=name):
            mid = os.path.join(work.name, name + ".mid")
            sc.write(mid, end + 4)
            return render_midi(mid, os.path.join(work.name, name + ".wav"))
        emit(name, "beat", "fluidsynth band for beat tracking: %s, %s" % (
            ", ".join(inst) + ", drums", "%d BPM" % bpm + (
                ", step to %d BPM at bar %d" % (change[1], change[0] + 1) if change else "") + (
                ", ramp to %d BPM over bars %d-%d" % (ramp[2], ramp[0] + 1, ramp[1]) if ramp
                else "") + (", %d quiet intro bars" % intro if intro else "")),
             make, {"beats_json": "beats.json"})
    work.cleanup()
    with open(os.path.join(out, "beats.json"), "w") as f:
        json.dump({"note": "beat times in seconds from the start of each WAV (the MIDI grid; "
                   "fluidsynth renders note-on at its time, no offset added); the intro is "
                   "on the same grid", "pieces": beats}, f, indent=1)
    with open(stamp, "w") as f:
        json.dump({"version": VERSION, "rate": SR, "files": manifest}, f, indent=1)
    return manifest


def ensure(out=None, log=None):
    """Build the corpus if needed (quietly) and return (folder, manifest list)."""
    d = corpus_dir(out)
    return d, build(d, log=log or (lambda s: None))


def entries(kind=None, out=None):
    d, m = ensure(out)
    return [dict(e, path=os.path.join(d, e["file"])) for e in m if kind in (None, e["kind"])]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", help="folder (default $%s or bench/out/corpus)" % ENV)
    ap.add_argument("--force", action="store_true", help="remake every file")
    ap.add_argument("--list", action="store_true", help="print the manifest")
    args = ap.parse_args()
    d = corpus_dir(args.out)
    m = build(d, force=args.force)
    if args.list:
        for e in m:
            print("%-40s %-7s %6.1f s  %s" % (e["file"], e["kind"], e["seconds"], e["what"]))
    print("corpus: %s (%d files)" % (d, len(m)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
