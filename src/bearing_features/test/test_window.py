# Copyright 2026 Bearing monitoring team
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""Window assembler: windows from stamps and the data-quality verdicts."""

import math

from bearing_features.window import (analysis_signal, assess, infer_rate, WindowAssembler,
                                     WindowConfig)
from bearing_msgs_py.schema import WindowStatus
from hypothesis import assume, given, HealthCheck, settings
from hypothesis import strategies as st
import numpy as np
import pytest

SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _clean(fs, seconds, seed=0, t0=0.0, jitter=0.0):
    """``seconds`` of samples plus two more, so that the last window is complete."""
    n = int(round(fs * seconds)) + 2
    rng = np.random.default_rng(seed)
    t = t0 + np.arange(n) / fs + jitter * rng.uniform(-0.5, 0.5, n) / fs
    return t, rng.standard_normal(n)


def _push_split(asm, t, x, cuts):
    out = []
    edges = [0] + sorted({int(c) for c in cuts if 0 < c < t.size}) + [t.size]
    for a, b in zip(edges, edges[1:]):
        out.extend(asm.push(t[a:b], x[a:b]))
    return out


fs_st = st.sampled_from([200.0, 500.0, 1000.0, 6000.0])
window_st = st.sampled_from([0.25, 0.5, 1.0])


@SETTINGS
@given(fs=fs_st, window_s=window_st, n_windows=st.integers(1, 6), seed=st.integers(0, 10_000),
       cuts=st.lists(st.integers(0, 40_000), max_size=8), t0=st.floats(-1e4, 1e9))
def test_clean_stream_gives_ok_windows_that_tile_the_input(fs, window_s, n_windows, seed, cuts,
                                                           t0):
    t, x = _clean(fs, window_s * n_windows, seed, t0=t0, jitter=0.02)
    wins = _push_split(WindowAssembler(WindowConfig(
        window_s=window_s, min_samples=16)), t, x, cuts)
    assert len(wins) == n_windows
    assert all(w.status == WindowStatus.OK for w in wins), [w.reason for w in wins]
    for w in wins:
        assert abs(w.samples.shape[0] - window_s * fs) <= 1
        assert w.fs == pytest.approx(fs, rel=5e-3)   # stamps jitter by 2 % of a period
        assert w.status_duration_s == 0.0
    np.testing.assert_allclose(np.diff([w.t_start for w in wins]), window_s, rtol=1e-9, atol=1e-6)
    got = np.concatenate([w.samples[:, 0] for w in wins])
    np.testing.assert_array_equal(got, x[:got.size])           # no loss, no duplication, in order


@SETTINGS
@given(fs=fs_st, window_s=window_st, hop_frac=st.sampled_from([0.25, 0.5, 1.0]),
       seed=st.integers(0, 10_000), cuts=st.lists(st.integers(0, 40_000), max_size=6))
def test_hop_sets_the_window_spacing(fs, window_s, hop_frac, seed, cuts):
    t, x = _clean(fs, 3 * window_s, seed)
    hop = hop_frac * window_s
    wins = _push_split(WindowAssembler(WindowConfig(
        window_s=window_s, hop_s=hop, min_samples=16)), t, x, cuts)
    assert len(wins) == int(np.floor((3 * window_s - window_s) / hop + 1e-9)) + 1
    assert all(w.ok for w in wins)
    np.testing.assert_allclose(np.diff([w.t_start for w in wins]), hop, atol=1e-9)


@SETTINGS
@given(fs=fs_st, seed=st.integers(0, 10_000), cuts=st.lists(st.integers(0, 40_000), max_size=8),
       where=st.floats(0.05, 0.95), kind=st.sampled_from(['nan', 'inf', 'absurd', 'flat', 'clip']))
def test_bad_values_never_reach_an_ok_window(fs, seed, cuts, where, kind):
    window_s = 1.0
    t, x = _clean(fs, 3 * window_s, seed)
    i = int(where * window_s * fs) + int(fs * window_s)        # inside the second window
    if kind == 'nan':
        x[i] = np.nan
    elif kind == 'inf':
        x[i] = -np.inf
    elif kind == 'absurd':
        x[i] = 5.0e4
    elif kind == 'flat':
        n = int(0.2 * fs)
        i = min(i, int(2 * fs) - n)
        # stuck mid-range: stuck at the window's peak is a rail (next test)
        x[i:i + n] = np.median(x[int(fs):int(2 * fs)])
    else:
        big = 3.0 * np.max(np.abs(x))
        i = min(i, int(2 * fs) - 12)
        x[i:i + 12] = big
    wins = _push_split(WindowAssembler(WindowConfig(
        window_s=window_s, min_samples=16)), t, x, cuts)
    assert [w.ok for w in wins] == [True, False, True]
    expected = {'nan': WindowStatus.NONFINITE, 'inf': WindowStatus.NONFINITE,
                'absurd': WindowStatus.CLIPPED, 'flat': WindowStatus.FLATLINE,
                'clip': WindowStatus.CLIPPED}[kind]
    assert wins[1].status == expected
    assert wins[1].status_duration_s > 0


def test_a_sensor_stuck_at_the_windows_peak_is_clipped_and_flat():
    # found by the test above: a run at the window's largest magnitude is what a clipped
    # sensor gives, so CLIPPED is reported first and FLATLINE is listed with it
    fs = 200.0
    t, x = _clean(fs, 3.0, seed=494)
    second = slice(int(fs), int(2 * fs))
    i = int(fs) + int(np.argmax(np.abs(x[second])))
    i = min(i, int(2 * fs) - 40)
    x[i:i + 40] = np.max(np.abs(x[second]))
    wins = _push_split(WindowAssembler(WindowConfig(window_s=1.0, min_samples=16)), t, x, [])
    assert wins[1].status == WindowStatus.CLIPPED
    assert set(wins[1].problems) == {WindowStatus.CLIPPED, WindowStatus.FLATLINE}


@SETTINGS
@given(fs=fs_st, seed=st.integers(0, 10_000), cuts=st.lists(st.integers(0, 40_000), max_size=8),
       where=st.floats(0.1, 0.9), gap_periods=st.integers(4, 400))
def test_missing_samples_are_a_gap_with_its_duration(fs, seed, cuts, where, gap_periods):
    t, x = _clean(fs, 3.0, seed)
    i = int((1.0 + where) * fs)
    gap = min(gap_periods, int(0.05 * fs) + 4)
    keep = np.ones(t.size, bool)
    keep[i:i + gap] = False
    wins = _push_split(WindowAssembler(WindowConfig(window_s=1.0, min_samples=16, min_fill=0.5)),
                       t[keep], x[keep], cuts)
    assert [w.ok for w in wins] == [True, False, True]
    assert wins[1].status == WindowStatus.GAP
    assert wins[1].status_duration_s == pytest.approx(gap / fs, rel=0.05, abs=1.5 / fs)


@SETTINGS
@given(fs=fs_st, seed=st.integers(0, 10_000), cuts=st.lists(st.integers(0, 40_000), max_size=8),
       n_dup=st.integers(1, 5))
def test_duplicate_and_out_of_order_stamps_are_dropped_and_flagged(fs, seed, cuts, n_dup):
    t, x = _clean(fs, 3.0, seed)
    i = int(1.5 * fs)
    t = np.concatenate((t[:i], t[i - n_dup:i], t[i:]))      # n_dup samples repeated
    x = np.concatenate((x[:i], x[i - n_dup:i] + 1.0, x[i:]))
    asm = WindowAssembler(WindowConfig(window_s=1.0, min_samples=16))
    wins = _push_split(asm, t, x, cuts)
    assert [w.status for w in wins] == [WindowStatus.OK, WindowStatus.BAD_STAMPS, WindowStatus.OK]
    assert asm.n_dropped == n_dup
    assert np.all(np.diff(wins[1].stamps) > 0)


@SETTINGS
@given(fs=fs_st, seed=st.integers(0, 10_000), cuts=st.lists(st.integers(0, 40_000), max_size=8),
       loop_at=st.floats(1.2, 2.8))
def test_backwards_time_jump_restarts(fs, seed, cuts, loop_at):
    # A bag looping: the stream starts over from its first stamp, partway through a
    # window (_clean adds two samples, so a loop within 3 periods of a window's end
    # completes that window: hypothesis found loop_at = 1.992 at 200 Hz).
    assume(loop_at - math.floor(loop_at) < 1.0 - 3.0 / fs)
    t1, x1 = _clean(fs, loop_at, seed, t0=100.0)
    t2, x2 = _clean(fs, 2.0, seed + 1, t0=100.0)
    t, x = np.concatenate((t1, t2)), np.concatenate((x1, x2))
    asm = WindowAssembler(WindowConfig(window_s=1.0, min_samples=16))
    wins = _push_split(asm, t, x, cuts)
    status = [w.status for w in wins]
    n_first = int(np.floor(loop_at))
    assert status[:n_first] == [WindowStatus.OK] * n_first
    assert status[n_first] == WindowStatus.TIME_JUMP
    assert status[n_first + 1:] == [WindowStatus.OK, WindowStatus.OK]
    assert wins[n_first + 1].t_start == pytest.approx(100.0)
    assert asm.n_restarts == 1


def test_rate_change_is_flagged():
    t1 = np.arange(6000) / 6000.0
    t2 = t1[-1] + (1 + np.arange(9000)) / 4000.0           # 6 kHz then 4 kHz
    x = np.random.default_rng(0).standard_normal(t1.size + t2.size)
    wins = WindowAssembler(WindowConfig(window_s=1.0)).push(np.concatenate((t1, t2)), x)
    assert wins[0].ok
    assert wins[1].status == WindowStatus.RATE_CHANGE      # 4 kHz after a 6 kHz window
    assert wins[1].fs == pytest.approx(4000.0)


def test_flush_reports_too_short():
    t, x = _clean(1000.0, 0.4)
    asm = WindowAssembler(WindowConfig(window_s=1.0, min_samples=16))
    assert asm.push(t, x) == []
    (w,) = asm.flush()
    assert w.status == WindowStatus.TOO_SHORT
    assert w.status_duration_s == pytest.approx(0.6, abs=0.01)
    assert asm.buffered == 0


def test_long_gap_moves_the_grid():
    # Burst handling off: the 48 s step is a gap.
    t1, x1 = _clean(1000.0, 1.5)
    t2, x2 = _clean(1000.0, 2.2, t0=50.0)
    wins = WindowAssembler(WindowConfig(window_s=1.0, min_samples=16, min_burst_samples=0)).push(
        np.concatenate((t1, t2)), np.concatenate((x1, x2)))
    assert [w.status for w in wins] == [WindowStatus.OK, WindowStatus.GAP, WindowStatus.OK,
                                        WindowStatus.OK]
    assert wins[2].t_start == pytest.approx(50.0)


def test_config_validation_and_rate_inference():
    with pytest.raises(ValueError):
        WindowConfig(window_s=0.0)
    with pytest.raises(ValueError):
        WindowConfig(hop_s=-1.0)
    assert infer_rate(np.arange(100) / 24000.0) == pytest.approx(24000.0)
    problems, fs = assess(np.arange(10) / 100.0, np.zeros((10, 1)),
                          0.0, WindowConfig(window_s=0.1))
    assert WindowStatus.FLATLINE in problems and fs == pytest.approx(100.0)


def test_analysis_signal_decimates_integer_multiples():
    t = np.arange(24000) / 24000.0
    x = np.sin(2 * np.pi * 100.0 * t)
    y, fs = analysis_signal(x, 24000.0)
    assert fs == 6000.0 and y.size == 6000
    np.testing.assert_allclose(y[500:-500], x[::4][500:-500], atol=1e-3)
    assert analysis_signal(x, 6000.0)[1] == 6000.0
    assert analysis_signal(x, 10000.0)[1] == 10000.0   # not an integer multiple: unchanged


def test_a_stream_that_stops_exactly_at_a_window_end_still_yields_that_window():
    # A 20 s bag at 6 kHz ends with the sample at 19.99983 s: both windows are complete.
    asm = WindowAssembler(WindowConfig(window_s=10.0))
    t = np.arange(120000) / 6000.0
    x = np.random.default_rng(0).normal(size=t.size)
    wins = asm.push(t, x)
    assert [w.status.name for w in wins] == ['OK', 'OK']
    assert [w.samples.shape[0] for w in wins] == [60000, 60000]
    assert asm.buffered == 0
    # ...but one sample short of the end it is still open.
    asm = WindowAssembler(WindowConfig(window_s=10.0))
    assert len(asm.push(t[:-1], x[:-1])) == 1


def _bursts(fs, burst_s, period_s, n_bursts, t0=0.0, seed=0):
    """Record ``burst_s`` of samples every ``period_s`` (PRONOSTIA: 0.1 s / 10 s)."""
    rng = np.random.default_rng(seed)
    n = int(round(fs * burst_s))
    t = np.concatenate([t0 + k * period_s + np.arange(n) / fs for k in range(n_bursts)])
    return t, rng.standard_normal(t.size)


@SETTINGS
@given(fs=st.sampled_from([12000.0, 25600.0]), burst_s=st.sampled_from([0.1, 0.2]),
       window_s=st.sampled_from([0.1, 0.5, 1.0]), n_bursts=st.integers(1, 6),
       seed=st.integers(0, 10_000), cuts=st.lists(st.integers(0, 20_000), max_size=6),
       t0=st.floats(0.0, 1e6))
def test_burst_stream_gives_one_ok_window_per_burst_and_nothing_between(
        fs, burst_s, window_s, n_bursts, seed, cuts, t0):
    assume(burst_s <= window_s or burst_s == 2 * window_s or window_s == 0.1)
    t, x = _bursts(fs, burst_s, 10.0, n_bursts, t0=t0, seed=seed)
    asm = WindowAssembler(WindowConfig(window_s=window_s))
    wins = _push_split(asm, t, x, cuts)
    if burst_s >= window_s:          # each burst fills its windows
        expected = n_bursts * int(round(burst_s / window_s))
    else:                            # a short burst closes when the next one begins
        expected = n_bursts - 1
    assert [w.status for w in wins] == [WindowStatus.OK] * expected, [w.reason for w in wins]
    assert sum(w.samples.shape[0] for w in wins) + asm.buffered == t.size
    for w in wins:       # a window never spans two bursts
        assert w.stamps[-1] - w.stamps[0] < burst_s


def test_a_burst_shorter_than_the_window_is_one_window_of_its_own_length():
    t, x = _bursts(25600.0, 0.1, 10.0, 3)
    wins = WindowAssembler(WindowConfig(window_s=1.0)).push(t, x)
    assert [w.status for w in wins] == [WindowStatus.OK] * 2     # the third is still open
    assert wins[0].window_s == pytest.approx(0.1, rel=1e-6)
    assert wins[1].t_start == pytest.approx(10.0)


def test_a_burst_below_the_minimum_is_too_short_and_burst_handling_can_be_off():
    t, x = _bursts(6000.0, 0.1, 10.0, 3)           # 600 samples per burst
    wins = WindowAssembler(WindowConfig(window_s=1.0, min_burst_samples=1024)).push(t, x)
    assert [w.status for w in wins] == [WindowStatus.TOO_SHORT] * 2
    assert '1024 needed' in wins[0].reason
    off = WindowAssembler(WindowConfig(window_s=1.0, min_burst_samples=0)).push(t, x)
    assert WindowStatus.OK not in [w.status for w in off]


@pytest.mark.parametrize('fs', [12000.0, 25600.0])
def test_epoch_nanosecond_stamps_give_the_exact_rate(fs):
    # 1.7e9 s since the epoch, rounded to whole ns as builtin_interfaces/Time carries them.
    t0_ns = 1_700_000_000_123_456_789
    n = int(2.5 * fs) + 2
    ns = t0_ns + np.round(np.arange(n) * (1e9 / fs)).astype(np.int64)
    x = np.random.default_rng(0).standard_normal(n)
    wins = WindowAssembler(WindowConfig(window_s=1.0)).push_ns(ns, x)
    assert len(wins) == 2 and all(w.ok for w in wins)
    for w in wins:
        assert w.fs == pytest.approx(fs, rel=1e-7)
    assert wins[0].end_s == pytest.approx(1_700_000_000.123456789 + (fs - 1) / fs, abs=1e-6)
    # As float epoch seconds the steps are quantized to 0.24 us: their median is a
    # different rate (11983.7 Hz for 12 kHz), which is why the node keeps integers.
    steps = np.diff(ns * 1e-9)
    assert abs(1.0 / np.median(steps) - fs) > 1e-4 * fs
