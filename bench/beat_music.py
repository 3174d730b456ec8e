"""Beat-test music for bench/beats.py: short pieces written here as Standard MIDI Files and
rendered by `fluidsynth` with fluid-soundfont-gm's FluidR3_GM.sf2 (real sampled instruments:
drum kit, electric bass, piano, strings, organ, guitar), 80-160 BPM, some with a tempo change
and some with a quiet intro (strings alone, before the band comes in). No speech. The true beat
times come from the score's own tempo map. The audio is made in a temporary folder, never kept
in the repository.
"""
import os

import numpy as np

import music_corpus
import wavio

RATE = music_corpus.SR


class Piece:
    """Notes on beats (floats), a tempo map (bpm from a beat on), General MIDI programs: a
    music_corpus.Score with the piece's name and length in beats."""

    def __init__(self, name, tempo, beats):
        self.name, self.tempo, self.beats = name, sorted(tempo), beats  # tempo: [(beat, bpm)]
        self.score = music_corpus.Score(self.tempo[0][1])
        for beat, bpm in self.tempo[1:]:
            self.score.set_tempo(beat, bpm)

    def program(self, ch, prog, volume):
        self.score.program(ch, prog, volume)

    def note(self, ch, beat, length, key, vel):
        self.score.note(ch, beat, length, key, vel)

    def beat_seconds(self, beat):
        """Seconds at a (fractional) beat under the tempo map."""
        return self.score.seconds(beat)


# Chords of a I-vi-IV-V progression in C (bass root, triad).
CHORDS = [(36, (60, 64, 67)), (45, (57, 60, 64)), (41, (57, 60, 65)), (43, (55, 59, 62))]


def _band(p, start, end, style, rng):
    """Drums, bass and comping from beat `start` to `end` (4/4)."""
    for b in range(start, end):
        bar, pos = divmod(b - start, 4)
        root, triad = CHORDS[bar % 4]
        if style != "no drums":
            kick = pos in (0, 2) or (style == "rock" and pos == 3 and bar % 2)
            if kick:
                p.note(9, b, 0.25, 36, 110 + rng.integers(0, 12))
            if pos in (1, 3):
                p.note(9, b, 0.25, 38, 100 + rng.integers(0, 20))
            for h in (0.0, 0.5):
                p.note(9, b + h, 0.2, 42, (80 if h == 0 else 60) + rng.integers(0, 15))
        p.note(1, b, 0.9, root, 100)
        if style == "no drums" or pos in (0, 2):
            for k in triad:
                p.note(2, b, 0.9 if style == "no drums" else 1.8, k, 75)


def pieces():
    rng = np.random.default_rng(24)
    out = []
    specs = [  # name, tempo map, beats, intro beats, style, comping program
        ("pop 96", [(0, 96)], 28, 0, "pop", 0),
        ("rock 128", [(0, 128)], 32, 0, "rock", 29),
        ("ballad 84, quiet intro", [(0, 84)], 26, 8, "pop", 0),
        ("funk 140 -> 116", [(0, 140), (20, 116)], 40, 0, "rock", 16),
        ("organ 108 -> 124 ramp, quiet intro", [(0, 108)] + [(8 + k, 108 + k) for k in range(1, 17)],
         36, 8, "pop", 16),
        ("fast 160", [(0, 160)], 44, 0, "rock", 29),
        ("piano and bass 112, no drums", [(0, 112)], 32, 0, "no drums", 0),
    ]
    for name, tempo, beats, intro, style, comp in specs:
        p = Piece(name, tempo, beats)
        p.program(1, 33, 110)  # electric bass (finger)
        p.program(2, comp, 90)
        p.program(3, 48, 70)  # strings
        p.score.cc(9, 0, 7, 120)  # drum kit volume
        for bar in range(0, beats, 4):  # a soft pad under everything, alone in the intro
            _, triad = CHORDS[(bar // 4) % 4]
            for k in triad:
                p.note(3, bar, 4.0, k - 12, 35 if bar < intro else 55)
        _band(p, intro, beats, style, rng)
        out.append(p)
    return out


def render(piece, folder):
    """The piece as a mono WAV in folder; returns (path, true beat times of the band, seconds).
    The intro's beats count too: the pad keeps time there, only quietly."""
    slug = "".join(c if c.isalnum() else "_" for c in piece.name)
    mid, wav = os.path.join(folder, slug + ".mid"), os.path.join(folder, slug + ".wav")
    piece.score.write(mid, piece.beats)
    seconds = piece.beat_seconds(piece.beats)
    # Cut where the score ends (an excerpt: no reverb tail).
    x = music_corpus.render_midi(mid, wav, gain=0.6)
    wavio.write(wav, RATE, x[:int(round(seconds * RATE))])
    os.remove(mid)
    return wav, [piece.beat_seconds(b) for b in range(piece.beats)], seconds
