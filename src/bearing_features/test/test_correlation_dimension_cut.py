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
The correlation-dimension pass with a cut-off gives the slope of the full pass, bit for bit.

The full pass (``cut=False``) is the reference; its vectorised distance loop is checked
against the plain loop over the pairs (the kernel before the vectorisation), on random
vectors and on bearing windows: simulated (bearing_sim, 10 s at 6 kHz, healthy and faulty)
and real (CWRU drive end, 1 s at 12 kHz decimated to 6 kHz as the node does).
"""

import math

from bearing_features import correlation_dimension as cdm
from bearing_features.embedding import delay_embed
from bearing_features.filters import bandpass
from bearing_features.window import analysis_signal
from conftest import datasets_root
import numba
import numpy as np
import pytest
from reference_systems import henon

# The plain loop's order of the sum (8 lanes, then the rest) is LLVM's for AVX-512.
HAS_AVX512 = '+avx512f' in numba.core.codegen.get_host_cpu_features()

CWRU_DIR = datasets_root() / 'cwru'
needs_cwru = pytest.mark.skipif(not CWRU_DIR.is_dir(),
                                reason=f'CWRU data folder {CWRU_DIR} is absent '
                                       '(set BEARING_DATASETS to the shared datasets folder)')
CWRU_RECORDS = ('normal_0_97', '12k_Drive_End_IR007_0_105', '12k_Drive_End_OR021@6_0_234',
                '12k_Drive_End_B007_0_118')


@numba.njit(cache=True, nogil=True, fastmath=cdm._FASTMATH)
def _plain_pass(v, inv_width, nbins):
    # The pair loop as it was before the vectorised pass: s = sum_k (v_ik - v_jk)^2 per pair.
    n, m = v.shape
    hist = np.zeros(nbins, dtype=np.int64)
    dmin = np.inf
    dmax = 0.0
    for i in range(n):
        vi = v[i]
        for j in range(i + 1, n):
            vj = v[j]
            s = v.dtype.type(0.0)
            for k in range(m):
                d = vi[k] - vj[k]
                s += d * d
            dmax = max(dmax, s)
            if s > 0.0:
                dmin = min(dmin, s)
            b = int(math.sqrt(s) * inv_width)
            if b >= nbins:
                b = nbins - 1
            hist[b] += 1
    return hist, math.sqrt(dmin), math.sqrt(dmax)


def _simulated(fault):
    from bearing_sim.simulator import Simulator
    from bearing_sim.spec import Scenario
    s = Scenario(speed_rpm=1500.0, fault=fault, noise_snr_db=20.0, seed=3)
    _, acc = Simulator(s).step(int(10 * s.sample_rate_hz))
    return acc[:, 1], s.sample_rate_hz, s.speed_rpm / 60.0


def _cwru(name):
    from bearing_sim.real_data import load_cwru
    rec = load_cwru(CWRU_DIR / f'{name}.mat')
    x, fs = analysis_signal(rec.drive_end[:int(rec.fs)], rec.fs, 6000.0)
    return x, fs, rec.speed_rpm / 60.0


def _cd_and_bandpass_vectors(x, fs, shaft_hz):
    # The two CD inputs of compute_indices: the window and its band shaft +- 20 Hz.
    return (delay_embed(x), delay_embed(bandpass(x, fs, max(shaft_hz - 20.0, 0.0),
                                                 shaft_hz + 20.0)))


@pytest.fixture(scope='module')
def bearing_vectors():
    out = {}
    for fault in ('none', 'inner', 'outer'):
        out['sim_' + fault], out['sim_' + fault + '_band'] = _cd_and_bandpass_vectors(
            *_simulated(fault))
    if CWRU_DIR.is_dir():
        for name in CWRU_RECORDS:
            out[name], out[name + '_band'] = _cd_and_bandpass_vectors(*_cwru(name))
    return out


def _centred(v):
    return cdm._centred_float32(v, 0)


def _inv_width(v):
    return 1.0 / cdm._fine_width(v)


@pytest.mark.skipif(not HAS_AVX512, reason='the plain loop is vectorised another way here')
@pytest.mark.parametrize('m', [2, 4, 7, 8, 15, 16, 23])
def test_pair_pass_sums_as_the_plain_loop_on_random_vectors(m):
    # Same histogram and extremes as the plain loop, bin for bin: every pair's float32
    # sum is the same number (a one-ulp change moves some of 2 million pairs' bins).
    v = _centred(np.random.default_rng(m).standard_normal((2001, m)))
    inv = _inv_width(v)
    h0, lo0, hi0 = _plain_pass(v, inv, cdm._FINE_BINS)
    h1, lo1, hi1 = cdm._fine_pass(v, 0, inv, np.inf, cdm._FINE_BINS, 1)
    np.testing.assert_array_equal(h1, h0)
    assert (lo1, hi1) == (lo0, hi0)


@pytest.mark.skipif(not HAS_AVX512, reason='the plain loop is vectorised another way here')
def test_pair_pass_sums_as_the_plain_loop_on_bearing_windows(bearing_vectors):
    for name, v in bearing_vectors.items():
        v = _centred(v)
        inv = _inv_width(v)
        h0, lo0, hi0 = _plain_pass(v, inv, cdm._FINE_BINS)
        h1, lo1, hi1 = cdm._fine_pass(v, 0, inv, np.inf, cdm._FINE_BINS, 2)
        assert np.array_equal(h1, h0) and (lo1, hi1) == (lo0, hi0), name


@pytest.mark.parametrize('theiler', [0, 7])
def test_histogram_below_the_cut_is_that_of_the_full_pass(bearing_vectors, theiler):
    v = _centred(bearing_vectors['sim_inner'])
    inv = _inv_width(v)
    full, lo, hi = cdm._fine_pass(v, theiler, inv, np.inf, cdm._FINE_BINS, 1)
    assert full.sum() == cdm._n_pairs(v.shape[0], theiler)
    sample = cdm._sample_sq(v, theiler)
    cut2 = np.float32(sample[sample.size // 50])          # about 2 % of the pairs below
    b_cut = cdm._fine_bin(cut2, inv)
    assert 100 < b_cut < cdm._FINE_BINS // 2
    assert 0.01 * full.sum() < full[:b_cut].sum() < 0.04 * full.sum()
    part, lo_c, hi_c = cdm._fine_pass(v, theiler, inv, cut2, b_cut + 1, 3)
    np.testing.assert_array_equal(part[:-1], full[:b_cut])
    assert part[-1] <= full[b_cut]
    assert (lo_c, hi_c) == (lo, hi)


def _slopes(v, **kw):
    w = _centred(v)
    cut = cdm._cut_slope(w, cdm._fine_width(w), 100, 'linear', kw.get('c_range', (1e-4, 1e-2)),
                         0, kw.get('workers'), 4)
    full = cdm.correlation_dimension_vectors(v, cut=False, **kw)
    return cut, full, cdm.correlation_dimension_vectors(v, **kw)


@pytest.mark.parametrize('name', ['sim_none', 'sim_inner', 'sim_outer'] + [
    pytest.param(r, marks=needs_cwru) for r in CWRU_RECORDS])
def test_cut_pass_gives_the_slope_of_the_full_pass(bearing_vectors, name):
    # The windows' own CD (not band-passed): the region lies well below the cut, so the
    # cut pass is used, and its slope is the full pass's to the last bit.
    cut, full, public = _slopes(bearing_vectors[name])
    assert cut is not None
    assert cut == full == public


def test_cut_pass_gives_the_slope_of_the_full_pass_on_noise_and_with_threads():
    v = delay_embed(np.random.default_rng(4).standard_normal(60000))
    for workers in (1, 2, 3):
        cut, full, public = _slopes(v, workers=workers)
        assert cut is not None and cut == full == public
        assert cut > 8.0


def test_band_passed_windows_take_the_full_pass(bearing_vectors):
    # The band shaft +- 20 Hz has fewer than four radii in the region: the fit takes
    # the radii nearest it (C up to ~0.8), so the sample sends it to the full pass.
    for name, v in bearing_vectors.items():
        if name.endswith('_band'):
            cut, full, public = _slopes(v)
            assert cut is None and public == full, name


def test_a_cut_that_does_not_clear_the_region_is_refused():
    # Region up to C = 0.2: a cut near the sample's largest distance leaves out a few
    # pairs only, but then C at the cut (< 1) is checked against the region's top.
    v = delay_embed(np.random.default_rng(4).standard_normal(60000))
    cut, full, public = _slopes(v, c_range=(1e-4, 0.9999999))
    assert cut is None and public == full


@pytest.mark.parametrize('system', ['henon', 'lorenz'])
def test_reference_systems_give_the_full_pass_slope(system, lorenz_states):
    if system == 'henon':
        v = delay_embed(henon(4000), m=2, tau=1, alpha=1)
    else:
        v = delay_embed(lorenz_states[:, 0], m=4, tau=10, alpha=10)[:4000]
    assert (cdm.correlation_dimension_vectors(v)
            == cdm.correlation_dimension_vectors(v, cut=False)
            == cdm.correlation_dimension_vectors(v, full_output=True).dimension)
