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
Accelerometer model.

Accelerometer model: optional mechanical resonance, anti-alias low-pass, decimation
to ``sample_rate_hz`` and additive Gaussian noise at a set SNR.

Streaming: the filter states are kept in a ``SensorState`` so consecutive chunks give
exactly the same samples as one long run (deterministic for a given seed).
"""
from __future__ import annotations

from dataclasses import dataclass

from numba import njit
import numpy as np
from scipy import signal

SENSOR_OVERSAMPLING = 4   # internal integration rate / output rate of the simulator (fixed)


@dataclass(frozen=True)
class SensorConfig:
    """
    Settings of the accelerometer model.

    sample_rate_hz : output rate (thesis: 6000 Hz)
    decimation : internal integration rate / output rate (integer >= 2)
    anti_alias_fraction : low-pass corner as a fraction of the output rate
    anti_alias_order : Butterworth order of the anti-alias filter
    resonance_hz : sensor mounted resonance (None = ideal sensor; ~24 kHz for HFRT)
    resonance_damping : damping ratio of that resonance
    """

    sample_rate_hz: float = 6000.0
    decimation: int = 4
    anti_alias_fraction: float = 0.4
    anti_alias_order: int = 8
    resonance_hz: float | None = None
    resonance_damping: float = 0.03


def design_filters(cfg: SensorConfig):
    """Second-order sections at the internal rate: [resonance], anti-alias."""
    fs_int = cfg.sample_rate_hz * cfg.decimation
    sos = []
    if cfg.resonance_hz is not None and cfg.resonance_hz < 0.45 * fs_int:
        wr = 2 * np.pi * cfg.resonance_hz
        b, a = signal.bilinear([wr * wr], [1.0, 2 * cfg.resonance_damping * wr, wr * wr],
                               fs=fs_int)
        sos.append(signal.tf2sos(b, a))
    sos.append(signal.butter(cfg.anti_alias_order,
                             cfg.anti_alias_fraction * cfg.sample_rate_hz,
                             fs=fs_int, output='sos'))
    return np.vstack(sos)


@njit(cache=True, nogil=True)
def sosfilt_kept(sos, x, zi, first, step, out):
    """
    Filter ``x`` (n, channels) along axis 0 and keep every ``step``-th output from ``first``.

    The arithmetic of ``scipy.signal.sosfilt`` (direct form II transposed, section by
    section, in the same order), so the samples are the same; ``zi`` (sections, 2,
    channels) is the state as scipy lays it out for ``axis=0`` and is updated in place.
    ``out`` (len(range(first, n, step)), channels) receives the kept samples: outputs
    that are dropped are never stored.
    """
    n_sections = sos.shape[0]
    for c in range(x.shape[1]):
        keep = first
        row = 0
        for i in range(x.shape[0]):
            x_cur = x[i, c]
            for s in range(n_sections):
                x_new = sos[s, 0] * x_cur + zi[s, 0, c]
                zi[s, 0, c] = sos[s, 1] * x_cur - sos[s, 4] * x_new + zi[s, 1, c]
                zi[s, 1, c] = sos[s, 2] * x_cur - sos[s, 5] * x_new
                x_cur = x_new
            if i == keep:
                out[row, c] = x_cur
                row += 1
                keep += step


class SensorState:
    """Filter state + noise generator for a 3-axis accelerometer."""

    def __init__(self, cfg: SensorConfig, noise_std: float = 0.0, seed: int = 0):
        self.cfg = cfg
        self.sos = design_filters(cfg)
        self.zi = np.zeros((self.sos.shape[0], 2, 3))
        self.noise_std = float(noise_std)
        self.rng = np.random.default_rng([int(seed), 7])
        self._phase = 0   # index of the next internal sample kept by the decimator

    def process(self, acc_internal: np.ndarray) -> np.ndarray:
        """Filter (n*decimation, 3) internal-rate accelerations to (n, 3) samples."""
        x = np.asarray(acc_internal, dtype=np.float64)
        step = self.cfg.decimation
        out = np.empty((len(range(self._phase, len(x), step)), x.shape[1]))
        # a new state array each call (as sosfilt returns one): a state handed on to
        # another SensorState is never changed behind its back
        self.zi = self.zi.copy()
        sosfilt_kept(self.sos, x, self.zi, self._phase, step, out)
        self._phase = (self._phase - len(x)) % step
        if self.noise_std > 0:
            out = out + self.rng.normal(0.0, self.noise_std, out.shape)
        return out


def noise_std_for_snr(reference_rms: float, snr_db) -> float:
    """Noise standard deviation giving ``snr_db`` relative to ``reference_rms``."""
    if snr_db is None:
        return 0.0
    return float(reference_rms) / 10.0 ** (float(snr_db) / 20.0)
