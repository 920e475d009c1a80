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
Machine background: what a housing accelerometer sees besides the bearing under test.

The model (2.7) gives the vibration of one bearing alone, far cleaner than any real
recording (its healthy correlation dimension is about 1, against 10.4 for the CWRU
healthy record and 8.1 in the thesis). A ``Background`` adds, per axis and with its own
random stream:

* broadband machine noise: white Gaussian of a set amplitude spectral density (so the
  same at every sample rate), band-limited by the sensor's anti-alias filter like every
  other input;
* coloured noise exciting a housing resonance: white noise through a 2nd-order
  resonator ``w_r^2 / (s^2 + 2 zeta w_r s + w_r^2)`` scaled to ``resonance_rms``;
* tones at shaft orders (other rotating components on the same shaft: 1x, 2x, 3x of
  an imbalanced / misaligned motor rotor, a gear mesh at a non-integer order of a
  second shaft), following the shaft angle, so they follow speed changes;
* tones at fixed frequencies (e.g. twice a 50 Hz line, the magnetic pull of a motor).

It is additive housing acceleration, not a force on the rotor: the bearing's own
motion, its healthy reference RMS (defect pulse size, section 4.2.1, and SNR) and so
the fault scenarios' definitions are unchanged by it. Amplitudes do not depend on
speed. Numpy/scipy plus one numba kernel for the tone sum, deterministic for a seed, and
chunking gives the same samples as one long run (the noise is drawn in time order, the
filter state and tone phases are carried).
"""
from __future__ import annotations

from dataclasses import dataclass, fields
import math
from pathlib import Path

from numba import njit
import numpy as np
from scipy import signal
import yaml

from .sensor import sosfilt_kept

BACKGROUND_FILE = 'backgrounds.yaml'


def _pairs(v, what):
    out = []
    for row in (v or ()):
        if len(row) != 2:
            raise ValueError(f'{what} entries must be (value, amplitude) pairs, got {row!r}')
        out.append((float(row[0]), float(row[1])))
    return tuple(out)


@dataclass(frozen=True)
class Background:
    """
    Parameters of the machine background (all amplitudes are accelerations, m/s^2).

    Attributes
    ----------
    broadband_asd : amplitude spectral density of the white broadband noise per axis,
        m/s^2/sqrt(Hz) (its RMS over a band B is broadband_asd sqrt(B))
    resonance_hz : housing resonance excited by coloured noise (None: none)
    resonance_damping : damping ratio zeta of that resonance
    resonance_rms : RMS of the resonance response per axis
    orders : ((shaft order, amplitude), ...) tones locked to the shaft angle
    lines_hz : ((frequency Hz, amplitude), ...) tones at fixed frequencies
    axis_gain : gains of the background on (x, y, z)

    """

    broadband_asd: float = 0.0
    resonance_hz: float | None = None
    resonance_damping: float = 0.05
    resonance_rms: float = 0.0
    orders: tuple = ()
    lines_hz: tuple = ()
    axis_gain: tuple = (1.0, 1.0, 1.0)

    def __post_init__(self):
        object.__setattr__(self, 'orders', _pairs(self.orders, 'orders'))
        object.__setattr__(self, 'lines_hz', _pairs(self.lines_hz, 'lines_hz'))
        object.__setattr__(self, 'axis_gain', tuple(float(g) for g in self.axis_gain))
        problems = background_problems(self)
        if problems:
            raise ValueError('background: ' + '; '.join(problems))


def background_problems(b: Background) -> list[str]:
    """Reasons why a background is invalid (empty list if valid)."""
    p = []
    if not (0.0 <= b.broadband_asd <= 10.0):
        p.append(f'broadband_asd must be in [0, 10] m/s^2/sqrt(Hz), got {b.broadband_asd}')
    if not (0.0 <= b.resonance_rms <= 1e3):
        p.append(f'resonance_rms must be in [0, 1000] m/s^2, got {b.resonance_rms}')
    if b.resonance_hz is not None and not (0.0 < b.resonance_hz <= 1e5):
        p.append(f'resonance_hz must be in (0, 1e5] Hz or None, got {b.resonance_hz}')
    if not (0.0 < b.resonance_damping < 1.0):
        p.append(f'resonance_damping must be in (0, 1), got {b.resonance_damping}')
    for o, a in b.orders:
        if not (0.0 < o <= 1000.0) or not (0.0 <= a <= 1e3):
            p.append(f'orders entry ({o}, {a}) needs order in (0, 1000], amplitude in [0, 1000]')
    for f, a in b.lines_hz:
        if not (0.0 < f <= 1e5) or not (0.0 <= a <= 1e3):
            p.append(f'lines_hz entry ({f}, {a}) needs frequency in (0, 1e5], '
                     'amplitude in [0, 1000]')
    if len(b.axis_gain) != 3 or any(not (0.0 <= g <= 10.0) for g in b.axis_gain):
        p.append(f'axis_gain must be three gains in [0, 10], got {b.axis_gain}')
    return p


def load_backgrounds(path=None) -> dict[str, Background]:
    """Named backgrounds from ``config/backgrounds.yaml`` (or ``path``)."""
    from .package_data import config_path
    p = Path(path) if path is not None else config_path(BACKGROUND_FILE)
    with open(p, encoding='utf-8') as f:
        raw = yaml.safe_load(f) or {}
    names = {f.name for f in fields(Background)}
    out = {}
    for name, d in raw.items():
        unknown = set(d or {}) - names
        if unknown:
            raise ValueError(f'background {name!r}: unknown fields {sorted(unknown)}')
        out[name] = Background(**(d or {}))
    return out


def as_background(value) -> Background | None:
    """Return a Background from None / 'none', a name of ``backgrounds.yaml``, a dict or itself."""
    if value is None or isinstance(value, Background):
        return value
    if isinstance(value, str):
        if value.strip().lower() in ('', 'none'):
            return None
        known = load_backgrounds()
        if value not in known:
            raise ValueError(f'unknown background {value!r}; known: none, '
                             + ', '.join(sorted(known)))
        return known[value]
    if isinstance(value, dict):
        return Background(**value)
    raise ValueError(f'background must be None, a name or a dict, got {type(value).__name__}')


def _resonator_sos(hz: float, zeta: float, fs: float):
    wr = 2.0 * math.pi * hz
    b, a = signal.bilinear([wr * wr], [1.0, 2.0 * zeta * wr, wr * wr], fs=fs)
    return signal.tf2sos(b, a)


def _sos_noise_gain(sos, n: int = 1 << 15) -> float:
    """RMS of the filter's output for unit white noise (from its impulse response)."""
    imp = np.zeros(n)
    imp[0] = 1.0
    h = signal.sosfilt(sos, imp)
    return float(np.sqrt(np.sum(h * h)))


@njit(cache=True, nogil=True)
def _add_tones(out, shaft_rel, order_phase, orders, line_phase, lines, fs, a_cos, a_sin):
    """
    Add the tones to ``out`` (n, 3) in place.

    Tone ``t`` at sample ``i`` has the phase ``order_phase[t] + shaft_rel[i] orders[t]``
    (shaft orders) or ``line_phase[t'] + (i / fs) lines[t']`` (lines, after the orders);
    ``sum_t a_t sin(ph_t + p_tk) = sum_t sin(ph_t) a_cos[t, k] + sum_t cos(ph_t) a_sin[t, k]``.
    The same arithmetic as the array form, without its (n, tones) temporaries.
    """
    n_orders = orders.shape[0]
    n_tones = a_cos.shape[0]
    for i in range(shaft_rel.shape[0]):
        t_rel = i / fs
        s0 = 0.0
        s1 = 0.0
        s2 = 0.0
        c0 = 0.0
        c1 = 0.0
        c2 = 0.0
        for t in range(n_tones):
            if t < n_orders:
                ph = order_phase[t] + shaft_rel[i] * orders[t]
            else:
                ph = line_phase[t - n_orders] + t_rel * lines[t - n_orders]
            sn = math.sin(ph)
            cs = math.cos(ph)
            s0 += sn * a_cos[t, 0]
            s1 += sn * a_cos[t, 1]
            s2 += sn * a_cos[t, 2]
            c0 += cs * a_sin[t, 0]
            c1 += cs * a_sin[t, 1]
            c2 += cs * a_sin[t, 2]
        out[i, 0] += s0 + c0
        out[i, 1] += s1 + c1
        out[i, 2] += s2 + c2


class BackgroundState:
    """
    Streaming generator of a ``Background`` at the rate ``fs`` (3 axes).

    The resonance noise is made in fixed blocks of ``BLOCK`` samples and served from a
    buffer (one filter call per block instead of per chunk: the node asks for ~100
    small chunks a second); fixed blocks keep the stream independent of the chunking.
    """

    BLOCK = 4096

    def __init__(self, bg: Background, fs: float, seed: int = 0):
        self.bg = bg
        self.fs = float(fs)
        self.seed = int(seed)
        # one stream per noise source, so any chunking draws the same numbers
        self.rng = np.random.default_rng([int(seed), 11])
        self.res_rng = np.random.default_rng([int(seed), 12])
        phase_rng = np.random.default_rng([int(seed), 13])
        self.orders = np.array([o for o, _ in bg.orders], dtype=float)
        self.lines = 2.0 * np.pi * np.array([f for f, _ in bg.lines_hz], dtype=float)
        self.amps = np.array([a for _, a in bg.orders + bg.lines_hz], dtype=float)
        self.tone_phase0 = phase_rng.uniform(0.0, 2.0 * np.pi, (len(self.amps), 3))
        self._a_cos = self.amps[:, None] * np.cos(self.tone_phase0)
        self._a_sin = self.amps[:, None] * np.sin(self.tone_phase0)
        self.order_phase = np.zeros(len(self.orders))   # order x shaft angle so far, mod 2 pi
        self.line_phase = np.zeros(len(self.lines))     # 2 pi f t so far, mod 2 pi
        self.gain = np.asarray(bg.axis_gain)
        self.sos = None
        self._res_buf = np.zeros((0, 3))
        if bg.resonance_hz is not None and bg.resonance_rms > 0 \
                and bg.resonance_hz < 0.45 * self.fs:
            self.sos = _resonator_sos(bg.resonance_hz, bg.resonance_damping, self.fs)
            self.res_scale = bg.resonance_rms / _sos_noise_gain(self.sos)
            self.zi = np.zeros((self.sos.shape[0], 2, 3))

    def _resonance(self, n: int) -> np.ndarray:
        while len(self._res_buf) < n:
            w = self.res_rng.standard_normal((self.BLOCK, 3))
            r = np.empty_like(w)
            sosfilt_kept(self.sos, w, self.zi, 0, 1, r)      # sosfilt's arithmetic
            self._res_buf = np.concatenate([self._res_buf, self.res_scale * r])
        out, self._res_buf = self._res_buf[:n], self._res_buf[n:]
        return out

    def step(self, shaft_rel: np.ndarray, shaft_end_rel: float) -> np.ndarray:
        """
        Next ``len(shaft_rel)`` samples, (n, 3) m/s^2.

        Parameters
        ----------
        shaft_rel : array of float
            Shaft angle at each sample minus the angle at the chunk start (rad).
        shaft_end_rel : float
            The same at the start of the next chunk.

        """
        bg = self.bg
        shaft_rel = np.asarray(shaft_rel, dtype=float)
        n = len(shaft_rel)
        out = np.zeros((n, 3))
        if bg.broadband_asd > 0:
            noise = self.rng.standard_normal((n, 3))
            noise *= bg.broadband_asd * math.sqrt(0.5 * self.fs)
            out += noise
        if self.sos is not None:
            out += self._resonance(n)
        if len(self.amps):
            _add_tones(out, shaft_rel, self.order_phase, self.orders, self.line_phase,
                       self.lines, self.fs, self._a_cos, self._a_sin)
            self.order_phase = (self.order_phase + self.orders * shaft_end_rel) % (2 * np.pi)
            self.line_phase = (self.line_phase + self.lines * (n / self.fs)) % (2 * np.pi)
        out *= self.gain
        return out
