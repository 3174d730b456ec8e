"""Quality metrics for time-stretched audio. All inputs are float arrays (samples,) or
(samples, channels) at signals.SR; 'ref' is the ground truth (or the input where stated).
A test output whose length differs from the reference is cut or zero-padded to the
reference length first (the length error is reported separately by length_error)."""
import numpy as np
import scipy.signal

SR = 44100

# STFT used by every spectral metric.
N_FFT = 2048
HOP = 512
LSD_FLOOR_DB = 60.0  # magnitudes are floored at (max of the reference) - 60 dB


def _mono(x):
    x = np.asarray(x, dtype=np.float64)
    return x.mean(axis=1) if x.ndim == 2 else x


def fit(y, n):
    """y cut or zero-padded to n samples (first axis)."""
    y = np.asarray(y, dtype=np.float64)
    if len(y) >= n:
        return y[:n]
    pad = np.zeros((n - len(y),) + y.shape[1:])
    return np.concatenate([y, pad])


def length_error(y, m):
    """Output length minus the requested length m, in samples (0 = exact)."""
    return len(y) - m


def stft_mag(x, hop=HOP, n_fft=N_FFT):
    """|STFT| of the channel mean: periodic Hann window of n_fft, hop `hop`, no padding at
    the edges (frames start at 0, hop, ...; the last frame that fits)."""
    x = _mono(x)
    if len(x) < n_fft:
        x = np.concatenate([x, np.zeros(n_fft - len(x))])
    w = scipy.signal.get_window("hann", n_fft)
    count = 1 + (len(x) - n_fft) // hop
    idx = np.arange(n_fft)[None, :] + hop * np.arange(count)[:, None]
    return np.abs(np.fft.rfft(x[idx] * w, axis=1))


def log_spectral_distance(y, ref, floor_db=LSD_FLOOR_DB):
    """Log-spectral distance in dB. Both signals: |STFT| (2048-point Hann, hop 512) of the
    channel mean, converted to 20*log10 and floored at (max over all of ref's bins) - floor_db.
    Per frame: RMS over frequency bins of the dB difference. Result: mean over the frames in
    which ref has any bin above the floor (silent frames carry no information)."""
    y = fit(y, len(ref))
    Y, G = stft_mag(y), stft_mag(ref)
    fl = 20 * np.log10(G.max() + 1e-30) - floor_db
    Yd = np.maximum(20 * np.log10(Y + 1e-30), fl)
    Gd = np.maximum(20 * np.log10(G + 1e-30), fl)
    active = (Gd > fl).any(axis=1)
    per_frame = np.sqrt(np.mean((Yd - Gd) ** 2, axis=1))
    return float(per_frame[active].mean())


def spectral_convergence(Y, G):
    """Spectral convergence between magnitude spectrograms (frames x bins), over the frames
    both have: Frobenius norm of (|Y| - |G|) divided by that of |G| (0 = identical, 1 = as
    large an error as the reference itself)."""
    k = min(len(Y), len(G))
    Y, G = Y[:k], G[:k]
    return float(np.linalg.norm(Y - G) / max(np.linalg.norm(G), 1e-30))


def spectral_convergence_gt(y, ref):
    """Spectral convergence vs ground truth on the STFT of log_spectral_distance."""
    return spectral_convergence(stft_mag(fit(y, len(ref))), stft_mag(ref))


# ---- f0 ---------------------------------------------------------------------------------

F0_WIN = 1024
F0_HOP = 256
F0_MIN, F0_MAX = 150.0, 350.0


def track_f0(x, fmin=F0_MIN, fmax=F0_MAX, win=F0_WIN, hop=F0_HOP):
    """f0 per frame by the YIN difference function: frame j covers samples
    [j*hop, j*hop + win); d(tau) = sum_i (x_i - x_{i+tau})^2 for tau in [SR/fmax, SR/fmin];
    the cumulative-mean-normalised d' picks the first dip below 0.15 (else its global minimum),
    refined to sub-sample by a parabola through d. Returns (frame centre times in s, f0 in Hz)."""
    x = _mono(x)
    tmin, tmax = int(np.floor(SR / fmax)), int(np.ceil(SR / fmin)) + 1
    count = max(0, 1 + (len(x) - win - tmax - 1) // hop)
    times, f0 = np.zeros(count), np.zeros(count)
    cs = np.concatenate([[0.0], np.cumsum(x * x)])
    for j in range(count):
        s = j * hop
        a = x[s:s + win]
        seg = x[s:s + win + tmax + 1]
        nf = 1 << int(np.ceil(np.log2(len(seg) + win)))
        r = np.fft.irfft(np.conj(np.fft.rfft(a, nf)) * np.fft.rfft(seg, nf), nf)[:tmax + 1]
        taus = np.arange(tmax + 1)
        e_tau = cs[s + taus + win] - cs[s + taus]
        d = e_tau[0] + e_tau - 2 * r
        d[0] = 0.0
        dn = d[1:] * np.arange(1, tmax + 1) / np.maximum(np.cumsum(d[1:]), 1e-30)
        dn = np.concatenate([[1.0], dn])
        rng = np.arange(tmin, tmax)
        below = np.where(dn[rng] < 0.15)[0]
        if len(below):
            i = rng[below[0]]
            while i + 1 < tmax and dn[i + 1] < dn[i]:
                i += 1
        else:
            i = rng[np.argmin(dn[rng])]
        i = int(np.clip(i, 1, tmax - 1))
        y0, y1, y2 = d[i - 1], d[i], d[i + 1]
        den = y0 - 2 * y1 + y2
        off = 0.5 * (y0 - y2) / den if den > 0 else 0.0
        f0[j] = SR / (i + np.clip(off, -1, 1))
        times[j] = (s + win / 2) / SR
    return times, f0


def f0_rmse_cents(y, ref, edge_s=0.1):
    """f0 RMSE in cents: track_f0 on y and on the ground truth ref (same frames), frames more
    than edge_s from either end only; RMS over frames of 1200*log2(f0_y / f0_ref). Comparing
    against the same tracker run on ref removes the tracker's own bias; track_f0 on ref itself
    is within ~0.3 cents of the analytic curve (see quality.py --selftest)."""
    y = fit(y, len(ref))
    t, fy = track_f0(y)
    _, fr = track_f0(ref)
    keep = (t > edge_s) & (t < len(ref) / SR - edge_s)
    c = 1200 * np.log2(np.maximum(fy[keep], 1e-9) / fr[keep])
    return float(np.sqrt(np.mean(c ** 2)))


def f0_rmse_cents_analytic(y, true_f0, edge_s=0.1):
    """f0 RMSE in cents against the analytic ground-truth curve true_f0 (Hz per output
    sample), read at each track_f0 frame centre; same frames as f0_rmse_cents. Includes the
    tracker's own error on a vibrato (about 1-2 cents: ground truth vs itself is not 0)."""
    t, fy = track_f0(fit(y, len(true_f0)))
    idx = np.clip(np.round(t * SR).astype(int), 0, len(true_f0) - 1)
    keep = (t > edge_s) & (t < len(true_f0) / SR - edge_s)
    c = 1200 * np.log2(np.maximum(fy[keep], 1e-9) / true_f0[idx][keep])
    return float(np.sqrt(np.mean(c ** 2)))


# ---- clicks ---------------------------------------------------------------------------------

ENV_S = 0.001
KEEP_DB = -6.0
EVENT_DB = -20.0
KEEP_WINDOW_S = 0.010


def envelope(x, width_s=ENV_S):
    """Amplitude envelope: sqrt of the centred moving average of x^2 over width_s (1 ms)."""
    x = _mono(x)
    n = max(1, int(round(width_s * SR)))
    return np.sqrt(np.maximum(np.convolve(x * x, np.ones(n) / n, mode="same"), 0.0))


def click_peak(inp):
    """The input's click level: median over clicks of the envelope maximum (used as 0 dB)."""
    return float(np.max(envelope(inp)))


def clicks_kept(y, times, peak, window_s=KEEP_WINDOW_S, keep_db=KEEP_DB):
    """Number of expected clicks (at `times`, s = r * t_k) whose output envelope maximum within
    +-window_s (10 ms) of the expected time is >= keep_db (-6 dB) relative to `peak`, the
    input's click envelope peak."""
    e = envelope(y)
    thr = peak * 10 ** (keep_db / 20)
    w = int(round(window_s * SR))
    kept = 0
    for t in times:
        i = int(round(t * SR))
        seg = e[max(0, i - w):i + w + 1]
        kept += int(len(seg) > 0 and seg.max() >= thr)
    return kept


def count_events(y, peak, event_db=EVENT_DB, min_sep_s=0.004, prominence_db=6.0):
    """Number of distinct events: peaks of the envelope (in dB) that are above event_db
    (-20 dB) relative to the input's click peak, stand out by at least prominence_db (6 dB)
    from the surrounding envelope, and are at least min_sep_s (4 ms) apart. A click repeated
    by the stretcher counts twice (doubling)."""
    e = 20 * np.log10(envelope(y) / peak + 1e-12)
    p, _ = scipy.signal.find_peaks(e, height=event_db, prominence=prominence_db,
                                   distance=max(1, int(round(min_sep_s * SR))))
    return int(len(p))


def onset_offsets_ms(y, times, peak, search_s=0.02):
    """Per expected click (time s = r * t_k): onset = first sample within +-search_s (20 ms)
    where |y| reaches half of the window's maximum |y|; offset = onset - expected, in ms.
    Clicks whose window maximum is below -20 dB of the input peak are skipped (lost clicks are
    counted by clicks_kept). The input's own onsets come out at exactly t_k (the click's first
    sample is its largest). Returns the list of signed offsets."""
    x = np.abs(_mono(y))
    w = int(round(search_s * SR))
    out = []
    for t in times:
        i = int(round(t * SR))
        a = max(0, i - w)
        seg = x[a:i + w + 1]
        if len(seg) == 0 or seg.max() < peak * 0.1:
            continue
        j = int(np.argmax(seg >= 0.5 * seg.max()))
        out.append(1000.0 * (a + j - i) / SR)
    return out


def median_abs(v):
    return float(np.median(np.abs(v))) if len(v) else float("nan")


# ---- stereo ---------------------------------------------------------------------------------

def _xcorr(a, b, maxlag):
    """c[k] for lags -maxlag..maxlag: sum_n a[n] * b[n + lag], normalised by |a||b|."""
    n = len(a)
    nf = 1 << int(np.ceil(np.log2(2 * n)))
    c = np.fft.irfft(np.conj(np.fft.rfft(a, nf)) * np.fft.rfft(b, nf), nf)
    c = np.concatenate([c[-maxlag:], c[:maxlag + 1]])
    return c / max(np.sqrt(np.sum(a * a) * np.sum(b * b)), 1e-30)


def itd_samples(y, edge_s=0.1, maxlag=60):
    """Inter-channel delay of the centre content, samples (positive: R later than L). Both
    channels are band-passed to 80-2000 Hz (4th-order Butterworth, zero phase), which keeps
    the centre tone and rejects the 3-8 kHz side content; the lag of the cross-correlation
    maximum within +-60 samples (less than half the 180 Hz period), parabola-refined,
    over the signal without edge_s at either end."""
    sos = scipy.signal.butter(4, [80, 2000], btype="bandpass", fs=SR, output="sos")
    e = int(edge_s * SR)
    l = scipy.signal.sosfiltfilt(sos, y[:, 0])[e:len(y) - e]
    r = scipy.signal.sosfiltfilt(sos, y[:, 1])[e:len(y) - e]
    c = _xcorr(l, r, maxlag)
    k = int(np.argmax(c))
    off = 0.0
    if 0 < k < len(c) - 1:
        den = c[k - 1] - 2 * c[k] + c[k + 1]
        off = 0.5 * (c[k - 1] - c[k + 1]) / den if den < 0 else 0.0
    return k - maxlag + off


def coherence(y, edge_s=0.1, maxlag_s=0.001):
    """Interaural coherence: the maximum over lags within +-1 ms of the normalised full-band
    cross-correlation of L and R (1 = identical up to a delay), without edge_s at either end."""
    e = int(edge_s * SR)
    l, r = y[e:len(y) - e, 0], y[e:len(y) - e, 1]
    return float(np.max(_xcorr(l, r, int(round(maxlag_s * SR)))))


# ---- real recordings --------------------------------------------------------------------------

SC_HOP_IN = 512


def spectral_convergence_hop(y, x, r, hop_in=SC_HOP_IN):
    """Spectral convergence of output y against the hop-scaled input x: |STFT| of x with a
    2048-point Hann window at hop 512, and of y with the same window at hop round(r * 512)
    (384 at r = 0.75, 768 at r = 1.5), so output frame j sits where the map sends input frame
    j; then spectral_convergence over the common frames. An ideal time-scale modification that
    keeps every short-time spectrum scores 0; it is a proxy, not a ground truth."""
    return spectral_convergence(stft_mag(y, hop=int(round(r * hop_in))), stft_mag(x, hop=hop_in))


ONSET_FFT = 1024
ONSET_HOP = 128


def detect_onsets(x, min_sep_s=0.05, delta=0.1):
    """Onset times (s) by spectral flux: |STFT| (1024-point Hann, hop 128), compressed as
    log(1 + 100 |X|), flux = sum over bins of the positive frame-to-frame increase, normalised
    to a maximum of 1; onsets are its peaks higher than delta (0.1) above a centred 0.2 s
    running median, at least min_sep_s (50 ms) apart. An onset's time is the centre of the later frame of the
    pair whose difference peaked (resolution: one hop, 2.9 ms)."""
    X = np.log1p(100 * stft_mag(x, hop=ONSET_HOP, n_fft=ONSET_FFT))
    flux = np.maximum(np.diff(X, axis=0), 0).sum(axis=1)
    flux /= max(flux.max(), 1e-30)
    med = scipy.signal.medfilt(flux, 2 * int(0.1 * SR / ONSET_HOP) + 1)
    p, _ = scipy.signal.find_peaks(flux, height=med + delta,
                                   distance=max(1, int(min_sep_s * SR / ONSET_HOP)))
    return (p + 1) * ONSET_HOP / SR + ONSET_FFT / 2 / SR


def onsets_through_map(out_onsets, in_onsets, r, tol_s=0.05):
    """Onset timing through the map t -> r*t: each input onset's expected time r*t is matched
    to the nearest unused output onset within tol_s (50 ms). Returns expected (count), matched,
    median_ms (median |offset| of matched ones, ms) and extra (output onsets left unmatched)."""
    out = list(np.sort(out_onsets))
    used = [False] * len(out)
    offs = []
    for t in np.sort(in_onsets) * r:
        best, bi = tol_s, -1
        for i, u in enumerate(out):
            if not used[i] and abs(u - t) <= best:
                best, bi = abs(u - t), i
        if bi >= 0:
            used[bi] = True
            offs.append(out[bi] - t)
    return {"expected": len(in_onsets), "matched": len(offs),
            "median_ms": 1000 * float(np.median(np.abs(offs))) if offs else float("nan"),
            "extra": int(len(out) - sum(used))}
