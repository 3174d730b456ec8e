"""Synthetic test signals with exact ground truth for any stretch ratio.

Every signal is a function of its *controls* (f0 curve, sweep, event times, envelopes). The
input is synth(r=1): N = round(SR * DURATION) samples. The ground truth for ratio r
(output duration / input duration) is the same synthesis with every control slowed by r,
evaluated on exactly M = round(r * N) samples:
  - a control curve c(t) becomes c(t / r) (vibrato rate / r, sweep over r * duration, fades / r);
  - event times t_k become r * t_k, but the event's own waveform (a click) is not stretched;
  - inter-channel delays stay the same number of samples (they are not time, they are space);
  - noise is fresh noise of the same spectrum and level (it has no timing to keep).
Phases are integrated from the instantaneous frequency, so pitch is identical at matching
points of the two timelines.
"""
import numpy as np
import scipy.signal

SR = 44100
DURATION = 3.0
N = int(round(SR * DURATION))

TONE_F0 = 220.0
TONE_HARMONICS = 10
VIBRATO_HZ = 5.0
VIBRATO_CENTS = 30.0

CHIRP_F0 = 200.0
CHIRP_F1 = 4000.0

CLICK_COUNT = 12
CLICK_FIRST_S = 0.15
CLICK_SPACING_S = 0.23
CLICK_PEAK = 0.8
CLICK_TAU_S = 0.0015
CLICK_LEN_S = 0.012
BACKGROUND_RMS = 0.001  # -60 dBFS white noise under the clicks

STEREO_DELAY = 13          # samples; R is the centre delayed by this much
STEREO_F0 = 180.0
STEREO_SIDE_GAIN = 0.25    # side content 12 dB under the centre


def out_length(r, n=N):
    """Exact output length for ratio r: M = round(r * N)."""
    return int(round(r * n))


def _fade(t, total, fade_s=0.02):
    """Raised-cosine fade in and out of fade_s seconds on a timeline of length total seconds."""
    a = np.clip(t / fade_s, 0.0, 1.0)
    b = np.clip((total - t) / fade_s, 0.0, 1.0)
    return np.sin(0.5 * np.pi * a) ** 2 * np.sin(0.5 * np.pi * b) ** 2


def tone_f0(r, m):
    """Ground-truth f0 (Hz) of the vibrato tone at every output sample for ratio r."""
    t = np.arange(m) / SR / r  # input-time of each output sample
    return TONE_F0 * 2.0 ** (VIBRATO_CENTS / 1200.0 * np.sin(2 * np.pi * VIBRATO_HZ * t))


def _phase(freq):
    """Phase (radians) integrated sample by sample from an instantaneous frequency in Hz."""
    return 2 * np.pi * np.concatenate(([0.0], np.cumsum(freq[:-1]))) / SR


def _harmonic(f0, t_in, harmonics):
    ph = _phase(f0)
    x = np.zeros_like(f0)
    for k in range(1, harmonics + 1):
        x += np.sin(k * ph) / k
    return x * _fade(t_in, DURATION)


def tone(r=1.0):
    """Harmonic tone, f0 220 Hz, 10 harmonics with amplitudes 1/k, vibrato 5 Hz +-30 cents."""
    m = out_length(r)
    t_in = np.arange(m) / SR / r
    return (0.25 * _harmonic(tone_f0(r, m), t_in, TONE_HARMONICS))[:, None]


def chirp(r=1.0):
    """Linear chirp 200 -> 4000 Hz over the whole duration (r * 3 s in the ground truth)."""
    m = out_length(r)
    t_in = np.arange(m) / SR / r
    f = CHIRP_F0 + (CHIRP_F1 - CHIRP_F0) * t_in / DURATION
    return (0.5 * np.sin(_phase(f)) * _fade(t_in, DURATION))[:, None]


def click_times(r=1.0):
    """Click onset times in seconds on the timeline of ratio r (r * t_k)."""
    return r * (CLICK_FIRST_S + CLICK_SPACING_S * np.arange(CLICK_COUNT))


def click_shape():
    """One click: exponentially decaying white noise (tau 1.5 ms, 12 ms), peak CLICK_PEAK."""
    rng = np.random.default_rng(1234)
    n = int(round(CLICK_LEN_S * SR))
    c = rng.standard_normal(n) * np.exp(-np.arange(n) / (CLICK_TAU_S * SR))
    c[0] = abs(c).max() * 1.5  # a sharp leading edge, so the onset is unambiguous
    return CLICK_PEAK * c / abs(c).max()


def clicks(r=1.0, seed=7):
    """Twelve clicks at r * t_k (onset = first sample of the click) over -60 dBFS white noise."""
    m = out_length(r)
    rng = np.random.default_rng(seed + int(round(r * 1000)))
    x = BACKGROUND_RMS * rng.standard_normal(m)
    c = click_shape()
    for t in click_times(r):
        i = int(round(t * SR))
        x[i:i + len(c)] += c[:max(0, m - i)]
    return x[:, None]


def stereo(r=1.0, seed=11):
    """Centre tone (f0 180 Hz with the same vibrato, harmonics 1..8) in L and, delayed 13
    samples, in R; plus different side content per channel: independent 3-8 kHz band noise,
    12 dB lower, in each channel."""
    m = out_length(r)
    pad = STEREO_DELAY
    mm = m + pad
    t_in = (np.arange(mm) - pad) / SR / r
    f0 = STEREO_F0 * 2.0 ** (VIBRATO_CENTS / 1200.0 * np.sin(2 * np.pi * VIBRATO_HZ * t_in))
    c = 0.3 * _harmonic(f0, t_in, 8)  # centre content defined on samples -pad .. m-1
    left = c[pad:]
    right = c[:m]  # right[n] = centre[n - 13]
    rng = np.random.default_rng(seed + int(round(r * 1000)))
    sos = scipy.signal.butter(6, [3000, 8000], btype="bandpass", fs=SR, output="sos")
    t = np.arange(m) / SR / r
    side = []
    for _ in range(2):
        s = scipy.signal.sosfilt(sos, rng.standard_normal(m + 4096))[4096:]
        s *= STEREO_SIDE_GAIN * 0.3 * 0.7 / np.sqrt(np.mean(s ** 2))
        side.append(s * _fade(t, DURATION))
    return np.stack([left + side[0], right + side[1]], axis=1)


SIGNALS = {"tone": tone, "chirp": chirp, "clicks": clicks, "stereo": stereo}
