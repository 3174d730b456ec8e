"""Proxies for time-stretch quality on real recordings, where no ground truth exists.

- onsets: spectral-flux onsets (metrics.detect_onsets) of the output, times scaled by 1/r,
  matched one-to-one to the input's within 30 ms: F1, and the count ratio out/in;
- round trip: stretch by r, back by 1/r with the same tool, log-spectral distance to the input
  (metrics.log_spectral_distance);
- long-term spectrum: 1/3-octave band levels of input and output (Welch PSD, per sample), the
  largest |change| over the bands within 30 dB of the input's strongest band;
- voiced frames kept (speech): frames voiced in the output over frames voiced in the input
  (a YIN dip below 0.2 in 60-400 Hz, frame energy within 40 dB of the loudest frame).
"""
import numpy as np
import scipy.signal

import metrics as mt

SR = mt.SR
ONSET_TOL_S = 0.03


def onset_match(out_onsets, in_onsets, r, tol_s=ONSET_TOL_S):
    """Greedy one-to-one matching by distance of in_onsets with out_onsets / r. Returns
    (F1, out count / in count)."""
    a = np.sort(np.asarray(in_onsets, dtype=float))
    b = np.sort(np.asarray(out_onsets, dtype=float)) / r
    if len(a) == 0 or len(b) == 0:
        return 0.0, (len(b) / len(a) if len(a) else float("nan"))
    d = np.abs(a[:, None] - b[None, :])
    pairs = np.argwhere(d <= tol_s)
    order = np.argsort(d[pairs[:, 0], pairs[:, 1]], kind="stable")
    ua, ub = set(), set()
    for i, j in pairs[order]:
        if i not in ua and j not in ub:
            ua.add(i)
            ub.add(j)
    hits = len(ua)
    p, rc = hits / len(b), hits / len(a)
    f1 = 2 * p * rc / (p + rc) if hits else 0.0
    return f1, len(b) / len(a)


THIRD_OCTAVE_CENTRES = 1000.0 * 2.0 ** (np.arange(-17, 14) / 3.0)  # 20 Hz .. 20 kHz


def third_octave_db(x, n_fft=8192):
    """Band levels in dB (power per sample) at THIRD_OCTAVE_CENTRES."""
    f, p = scipy.signal.welch(mt._mono(x), fs=SR, nperseg=n_fft, noverlap=n_fft // 2)
    out = np.empty(len(THIRD_OCTAVE_CENTRES))
    for k, fc in enumerate(THIRD_OCTAVE_CENTRES):
        sel = (f >= fc * 2 ** (-1 / 6)) & (f < fc * 2 ** (1 / 6))
        out[k] = 10 * np.log10(p[sel].sum() + 1e-30) if sel.any() else -300.0
    return out


def band_change(y, x, within_db=30.0):
    """(largest |dB change|, its band centre Hz) over the 1/3-octave bands of x within
    within_db of x's strongest band."""
    bx, by = third_octave_db(x), third_octave_db(y)
    sel = bx >= bx.max() - within_db
    diff = np.where(sel, by - bx, 0.0)
    k = int(np.argmax(np.abs(diff)))
    return float(diff[k]), float(THIRD_OCTAVE_CENTRES[k])


def voiced_fraction(x, hop=512, win=1024, fmin=60.0, fmax=400.0, thresh=0.2, floor_db=40.0):
    """Fraction of frames judged voiced: the YIN cumulative-mean-normalised difference dips
    below thresh at a lag in [SR/fmax, SR/fmin], and the frame energy lies within floor_db of
    the loudest frame. Frames below the energy floor do not count either way."""
    x = mt._mono(x)
    tmin, tmax = int(SR / fmax), int(SR / fmin) + 1
    count = max(0, 1 + (len(x) - win - tmax - 1) // hop)
    if count == 0:
        return 0.0, 0
    idx = np.arange(count) * hop
    energy = np.array([np.dot(x[s:s + win], x[s:s + win]) for s in idx])
    loud = energy > energy.max() * 10 ** (-floor_db / 10)
    cs = np.concatenate([[0.0], np.cumsum(x * x)])
    nf = 1 << int(np.ceil(np.log2(win + tmax + 1 + win)))
    voiced = 0
    taus = np.arange(tmax + 1)
    for j in np.nonzero(loud)[0]:
        s = idx[j]
        a, seg = x[s:s + win], x[s:s + win + tmax + 1]
        r = np.fft.irfft(np.conj(np.fft.rfft(a, nf)) * np.fft.rfft(seg, nf), nf)[:tmax + 1]
        e = cs[s + taus + win] - cs[s + taus]
        d = e[0] + e - 2 * r
        d[0] = 0.0
        dn = d[1:] * np.arange(1, tmax + 1) / np.maximum(np.cumsum(d[1:]), 1e-30)
        if dn[tmin - 1:tmax - 1].min() < thresh:
            voiced += 1
    return voiced / max(1, int(loud.sum())), int(loud.sum())


def all_proxies(x, y, y_back, r, speech=False, in_onsets=None):
    """Every proxy for one input x, its stretch y (length round(r*len(x))) and its round trip
    y_back (any length; cut or padded to len(x))."""
    ons_in = mt.detect_onsets(x) if in_onsets is None else in_onsets
    f1, ratio = onset_match(mt.detect_onsets(y), ons_in, r)
    out = {"f1": f1, "ratio": ratio}
    out["rt_lsd"] = (mt.log_spectral_distance(mt.fit(y_back, len(x)), x)
                     if y_back is not None else float("nan"))
    out["band_db"], out["band_hz"] = band_change(y, x)
    if speech:
        vx, _ = voiced_fraction(x)
        vy, _ = voiced_fraction(y)
        out["voiced"] = vy / vx if vx > 0 else float("nan")
    return out
