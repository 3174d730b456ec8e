"""WAV reading and writing for the benchmarks.

Inputs are written as 32-bit signed integer PCM: every peer reads it, quantisation is far below
any metric (-186 dBFS), and SoundTouch 2.3.2's soundstretch mis-scales 32-bit *float* WAV input
(its output comes back about 3 dB too loud), so float input would penalise it unfairly.
"""
import warnings

import numpy as np
import scipy.io.wavfile


def write(path, rate, x):
    """Write x (samples,) or (samples, channels), floats in [-1, 1), as 32-bit PCM WAV."""
    x = np.asarray(x, dtype=np.float64)
    q = np.clip(np.round(x * 2.0**31), -2.0**31, 2.0**31 - 1).astype(np.int32)
    scipy.io.wavfile.write(path, rate, q)


def read(path):
    """Read any PCM/float WAV; return (rate, float64 array (samples, channels)) scaled to [-1, 1)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rate, x = scipy.io.wavfile.read(path)
    if x.dtype == np.uint8:
        y = (x.astype(np.float64) - 128.0) / 128.0
    elif x.dtype == np.int16:
        y = x.astype(np.float64) / 2.0**15
    elif x.dtype == np.int32:
        y = x.astype(np.float64) / 2.0**31
    else:
        y = x.astype(np.float64)
    if y.ndim == 1:
        y = y[:, None]
    return rate, y
