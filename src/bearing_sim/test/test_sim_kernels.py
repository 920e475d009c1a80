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

"""
Tests of the simulator's compiled kernels.

The numba kernels of the sensor filter and the background tones against the scipy and
array forms they replace: the same samples to rounding, whatever the chunking.
"""
from bearing_sim.background import _add_tones, BackgroundState, load_backgrounds
from bearing_sim.sensor import design_filters, SensorConfig, SensorState, sosfilt_kept
import numpy as np
import pytest
from scipy import signal


@pytest.mark.parametrize('first, step', [(0, 1), (0, 4), (3, 4), (2, 3), (9, 4)])
def test_kept_samples_are_scipys_sosfilt_decimated(first, step):
    cfg = SensorConfig(sample_rate_hz=6000.0, decimation=4, resonance_hz=2000.0)
    sos = design_filters(cfg)
    rng = np.random.default_rng(5)
    x = rng.standard_normal((1001, 3)) * [1.0, 30.0, 1e-3]
    zi = rng.standard_normal((sos.shape[0], 2, 3))
    want, want_zi = signal.sosfilt(sos, x, axis=0, zi=zi)
    want = want[first::step]
    got = np.empty((len(range(first, len(x), step)), 3))
    got_zi = zi.copy()
    sosfilt_kept(sos, x, got_zi, first, step, got)
    assert got.shape == want.shape
    scale = np.abs(want).max(axis=0)
    assert np.all(np.abs(got - want) <= 1e-13 * scale), np.abs(got - want).max(axis=0)
    assert np.allclose(got_zi, want_zi, rtol=1e-13, atol=0.0)


def test_sensor_in_chunks_equals_one_call_and_leaves_a_handed_on_state_alone():
    cfg = SensorConfig(sample_rate_hz=6000.0, decimation=4)
    x = np.random.default_rng(2).standard_normal((4003, 3))
    whole = SensorState(cfg).process(x)
    st = SensorState(cfg)
    parts = [st.process(x[a:b]) for a, b in ((0, 1), (1, 6), (6, 2400), (2400, 4003))]
    assert np.array_equal(np.concatenate(parts), whole)
    assert len(whole) == 1001
    zi = st.zi
    kept = zi.copy()
    st.process(x[:100])
    assert np.array_equal(zi, kept)


def test_tone_kernel_is_the_array_form_of_the_tone_sum():
    bg = load_backgrounds()['machine']
    st = BackgroundState(bg, 24000.0, seed=3)
    n = 2400
    # a shaft angle that is not a straight line (a speed ramp)
    shaft_rel = 2 * np.pi * 25.0 * np.arange(n) / 24000.0 * (1.0 + 1e-3 * np.arange(n) / n)
    order_phase = np.array([0.3, 1.1, 6.0, 2.5])
    line_phase = np.array([4.0])
    t_rel = np.arange(n) / st.fs
    ph = np.concatenate([order_phase + np.outer(shaft_rel, st.orders),
                         line_phase + np.outer(t_rel, st.lines)], axis=1)
    want = np.sin(ph) @ st._a_cos + np.cos(ph) @ st._a_sin
    got = np.full((n, 3), 0.25)
    _add_tones(got, shaft_rel, order_phase, st.orders, line_phase, st.lines, st.fs,
               st._a_cos, st._a_sin)
    assert np.abs(want).max() > 0.3
    assert np.allclose(got - 0.25, want, rtol=0.0, atol=1e-13)
