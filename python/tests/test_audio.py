"""tfwarp.stretch, StreamStretcher, cycle and align against the tfwarp command."""
import json
import warnings

import numpy as np
import pytest
import scipy.io.wavfile

import tfwarp

from conftest import MEDIA

RATE = 44100


def tone(seconds, hz, channels=1):
    t = np.arange(int(seconds * RATE)) / RATE
    x = 0.5 * np.sin(2 * np.pi * hz * t) + 0.2 * np.sin(2 * np.pi * 3.1 * hz * t)
    x = x * (1 + 0.5 * np.sin(2 * np.pi * 1.3 * t))  # a changing level, so windows differ
    cols = [np.roll(x, 37 * c) for c in range(channels)]
    return np.stack(cols, axis=1).astype(np.float32) if channels > 1 else x.astype(np.float32)


def cli_stretch(cli, tmp_path, samples, *options):
    src, dst = tmp_path / "in.wav", tmp_path / "out.wav"
    scipy.io.wavfile.write(src, RATE, samples)
    cli("stretch", src, dst, *options)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # libsndfile's PEAK chunk
        rate, out = scipy.io.wavfile.read(dst)
    assert rate == RATE and out.dtype == np.float32
    return out


@pytest.mark.parametrize(
    "channels, kwargs, options",
    [
        (1, {"factor": 1.37}, ["--factor", "1.37"]),
        (2, {"factor": 0.6}, ["--factor", "0.6"]),
        (2, {"length": 100001}, ["--length", "100001"]),
        (1, {"duration": 2.5, "window": 441}, ["--duration", "2.5", "--window", "441"]),
    ],
)
def test_stretch_gives_the_commands_samples(cli, tmp_path, channels, kwargs, options):
    x = tone(2.0, 220.0, channels)
    ours = tfwarp.stretch(x, RATE, **kwargs)
    theirs = cli_stretch(cli, tmp_path, x, *options)
    assert ours.dtype == np.float32 and ours.shape == theirs.shape
    assert np.array_equal(ours, theirs)


def test_stretch_by_time_map_matches_the_command(cli, tmp_path):
    x = tone(2.0, 180.0)
    points = [(0.0, 0.0), (0.8, 1.4), (2.0, 2.6)]
    (tmp_path / "map.csv").write_text("".join(f"{a},{b}\n" for a, b in points))
    ours = tfwarp.stretch(x, RATE, time_map=points)
    theirs = cli_stretch(cli, tmp_path, x, "--timemap", tmp_path / "map.csv")
    assert len(ours) == round(2.6 * RATE)
    assert np.array_equal(ours, theirs)


def test_threads_do_not_change_the_samples():
    x = tone(14.0, 200.0)
    assert np.array_equal(tfwarp.stretch(x, RATE, factor=1.2), tfwarp.stretch(x, RATE, factor=1.2, threads=3))


@pytest.mark.parametrize("block", [1000, 44100, 123457])
def test_streaming_block_by_block_equals_the_whole_buffer(block):
    x = tone(9.0, 150.0, 2)
    whole = tfwarp.stretch(x, RATE, factor=1.3)
    s = tfwarp.StreamStretcher(2, RATE, factor=1.3)
    parts = []
    for i in range(0, len(x), block):
        s.push(x[i : i + block])
        parts.append(s.pull())
    s.finish()
    parts.append(s.pull())
    streamed = np.concatenate(parts)
    assert s.output_length == 0  # length unknown in advance
    assert np.array_equal(streamed, whole)


def test_a_stream_of_known_length_comes_out_at_the_length_asked():
    x = tone(3.0, 300.0)
    s = tfwarp.StreamStretcher(1, RATE, input_frames=len(x), length=77777)
    s.push(x)
    s.finish()
    out = s.pull()
    assert s.output_length == 77777 and out.shape == (77777, 1)
    assert np.array_equal(out[:, 0], tfwarp.stretch(x, RATE, length=77777))


def test_cycle_finds_the_pitch_period(cli, tmp_path):
    t = np.arange(RATE) / RATE
    x = (0.5 * np.sin(2 * np.pi * 250 * t) + 0.2 * np.sin(2 * np.pi * 500 * t + 1)).astype(np.float32)
    found = tfwarp.cycle(x, RATE)
    assert found["found"] and abs(found["cycle_seconds"] - 1 / 250.0) < 1e-5
    scipy.io.wavfile.write(tmp_path / "t.wav", RATE, x)
    report = json.loads(cli("cycle", tmp_path / "t.wav", "--json").stdout)
    assert found["cycle_samples"] == pytest.approx(report["cycle_samples"], abs=1e-9)
    assert found["confidence"] == pytest.approx(report["confidence"], abs=1e-9)


def test_align_recovers_a_known_retiming():
    rate, guide = scipy.io.wavfile.read(MEDIA / "voice.wav")
    guide = guide.astype(np.float32) / 32768.0
    seconds = len(guide) / rate
    points = [(0.0, 0.0), (seconds * 0.4, seconds * 0.4 * 1.15), (seconds, seconds * 1.1)]
    dub = tfwarp.stretch(guide, rate, time_map=points)  # dub time = map(guide time)
    result = tfwarp.align(guide, dub, rate)
    m = result["map"]  # rows (dub_s, guide_s)
    assert m.shape[1] == 2 and np.all(np.diff(m[:, 0]) > 0)
    known = tfwarp.TimeMap.from_points(points, seconds).inverse()
    probe = np.linspace(0.2, dub.shape[0] / rate - 0.2, 25)
    error = np.abs(np.interp(probe, m[:, 0], m[:, 1]) - [known.output_of_input(t) for t in probe])
    assert error.max() < 0.05
    assert result["confidence"] > 0.5 and all("confidence" in s for s in result["segments"])


def test_bad_input_raises_the_commands_message():
    x = tone(1.0, 200.0)
    with pytest.raises(ValueError, match="give exactly one of --factor"):
        tfwarp.stretch(x, RATE)
    with pytest.raises(ValueError, match="out of range: the supported range for audio is 0.05 .. 20"):
        tfwarp.stretch(x, RATE, factor=25.0)
    with pytest.raises(ValueError, match="time_map: time map pair"):
        tfwarp.stretch(x, RATE, time_map=[(0.5, 0.5), (0.4, 0.9)])
    with pytest.raises(ValueError, match="no samples"):
        tfwarp.stretch(np.zeros(0, np.float32), RATE, factor=2.0)
    with pytest.raises(ValueError):
        tfwarp.stretch(np.zeros((4, 4, 4), np.float32), RATE, factor=2.0)
    with pytest.raises(ValueError, match="use factor"):
        tfwarp.StreamStretcher(1, RATE, length=100)


def test_time_map_round_trip():
    m = tfwarp.TimeMap.from_points([(1.0, 2.0), (3.0, 3.5)], 4.0)
    assert m.output_of_input(1.0) == pytest.approx(2.0)
    assert m.inverse().output_of_input(m.output_of_input(2.2)) == pytest.approx(2.2)
    assert m.points.shape == (4, 2) and m.max_rate == pytest.approx(2.0)


def cli_failure(tmp_path, *args):
    """stderr of a `tfwarp` run that must fail with status 2."""
    import os
    import subprocess

    done = subprocess.run([os.environ["TFWARP_CLI"], *map(str, args)], capture_output=True, text=True)
    assert done.returncode == 2, done.stderr
    return done.stderr.strip()


@pytest.mark.parametrize("factor", [0.04, 25.0])
def test_a_refused_factor_has_the_commands_message(cli, tmp_path, factor):
    x = tone(0.5, 200.0)
    scipy.io.wavfile.write(tmp_path / "in.wav", RATE, x)
    stderr = cli_failure(tmp_path, "stretch", tmp_path / "in.wav", tmp_path / "out.wav", "--factor", factor)
    with pytest.raises(ValueError) as refused:
        tfwarp.stretch(x, RATE, factor=factor)
    assert stderr == "tfwarp: error: " + str(refused.value)


@pytest.mark.parametrize("kwargs, options", [({"factor": 8.0}, ["--factor", "8"]), ({"factor": 0.1}, ["--factor", "0.1"]),
                                             ({"length": 200000}, ["--length", "200000"])])
def test_a_factor_beyond_the_quality_range_warns_as_the_command_does(cli, tmp_path, kwargs, options):
    x = tone(0.5, 200.0)
    scipy.io.wavfile.write(tmp_path / "in.wav", RATE, x)
    stderr = cli("stretch", tmp_path / "in.wav", tmp_path / "out.wav", *options).stderr
    with pytest.warns(UserWarning) as caught:
        out = tfwarp.stretch(x, RATE, **kwargs)
    assert stderr.splitlines()[0] == "tfwarp: warning: " + str(caught[0].message)
    assert out.shape[0] == (kwargs["length"] if "length" in kwargs else round(len(x) * kwargs["factor"]))


def test_no_warning_inside_the_quality_range():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        tfwarp.stretch(tone(0.5, 200.0), RATE, factor=1.5)


def test_a_stronger_repetition_beyond_the_range_is_reported_as_the_command_does(cli, tmp_path):
    # Periods of 115 and 23 samples at 1 kHz: the 23-sample one lies in the default range
    # (2 .. 50 ms) but matches only partly; the real cycle (115 ms) lies beyond it.
    rate = 1000
    n = np.arange(4000)
    x = (np.sin(2 * np.pi * n / 115.0) + 0.6 * np.sin(2 * np.pi * n / 23.0)).astype(np.float32) * 0.4
    scipy.io.wavfile.write(tmp_path / "fig14.wav", rate, x)
    report = json.loads(cli("cycle", tmp_path / "fig14.wav", "--json").stdout)
    found = tfwarp.cycle(x, rate)
    assert found["found"] == report["found"]
    assert ("beyond_seconds" in found) == ("beyond_seconds" in report)
    if "beyond_seconds" in report:
        assert not found["found"]
        assert found["beyond_seconds"] == pytest.approx(report["beyond_seconds"], abs=1e-9)


def test_align_defaults_are_the_commands(cli, tmp_path):
    rate, guide = scipy.io.wavfile.read(MEDIA / "voice.wav")
    guide = guide.astype(np.float32) / 32768.0
    seconds = len(guide) / rate
    points = [(0.0, 0.0), (seconds * 0.5, seconds * 0.5 * 1.2), (seconds, seconds * 1.1)]
    dub = tfwarp.stretch(guide, rate, time_map=points)
    scipy.io.wavfile.write(tmp_path / "dub.wav", rate, dub)
    cli("align", MEDIA / "voice.wav", tmp_path / "dub.wav", tmp_path / "out.wav", "--map-out", tmp_path / "map.csv",
        "--report", tmp_path / "report.json")
    rows = [line.split(",") for line in (tmp_path / "map.csv").read_text().splitlines()[1:] if line]
    command_map = np.array([[float(a), float(b)] for a, b, *_ in rows])
    result = tfwarp.align(guide, dub, rate)
    m = result["map"]
    # The segments, and which of them are too uncertain to trust, by the command's rule.
    report = json.loads((tmp_path / "report.json").read_text())
    assert [s["poor"] for s in result["segments"]] == [s["poor"] for s in report["segments"]]
    assert [s["entry_rate"] for s in result["segments"]] == pytest.approx([s["entry_rate"] for s in report["segments"]])
    probe = np.linspace(0.0, min(m[-1, 0], command_map[-1, 0]), 200)
    gap = np.abs(np.interp(probe, m[:, 0], m[:, 1]) - np.interp(probe, command_map[:, 0], command_map[:, 1]))
    assert gap.max() < 1e-4
