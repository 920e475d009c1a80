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
Streaming simulator: continues the state of (2.7) chunk by chunk.

``Simulator(scenario).step(n)`` returns the next ``n`` samples; ``update(**changes)``
changes parameters at run time (speed, clearance, damping, fault, ...) without
restarting the motion. Chunking does not change the result: the random pulse slip and
the sensor noise are drawn in time order from generators seeded by ``seed``.
"""
from __future__ import annotations

from dataclasses import replace
import math

import numpy as np
from scipy import optimize

from . import faults as fl
from .background import BackgroundState
from .model import ModelParams, potential, rk4_chunk
from .sensor import noise_std_for_snr, SENSOR_OVERSAMPLING, SensorConfig, SensorState
from .spec import Scenario
from .stiffness import element_stiffness

_STRUCTURAL = ('bearing', 'clearance_um', 'damping', 'radial_load_n', 'mass_kg')


def model_params(s: Scenario) -> ModelParams:
    """Model parameters of (2.7) for a scenario."""
    b = s.resolved_bearing()
    return ModelParams(k=element_stiffness(b), n_exp=b.load_exponent, clearance_m=s.clearance_m(),
                       mass_kg=s.mass(), damping=s.damping_ns_per_m(), load_n=s.load_n(),
                       n_elements=b.n_elements)


def static_equilibrium(p: ModelParams, theta_c: float = 0.0, x0: float = 0.0):
    """
    Return the static equilibrium of the model.

    Equilibrium (x_e, y_e) of (2.13) at cage angle ``theta_c`` (quasi-static, omega ~ 0),
    the minimiser of the convex potential (see ``model.potential``).
    """
    d0 = (p.load_n / p.k) ** (1.0 / p.n_exp)
    y_guess = -(p.clearance_m + d0)
    scale = max(d0, 1e-7)

    def fun(z):
        return potential(z[0] * scale, z[1] * scale, theta_c, p) / (p.load_n * scale)

    res = optimize.minimize(fun, [x0 / scale, y_guess / scale], method='Nelder-Mead',
                            options={'xatol': 1e-10, 'fatol': 1e-14, 'maxiter': 4000})
    return float(res.x[0] * scale), float(res.x[1] * scale)


def natural_frequency_max(p: ModelParams, theta_c: float = 0.0) -> float:
    """
    Return the largest linearised natural frequency.

    Largest linearised natural frequency (rad/s) at the static equilibrium:
    sqrt(max eigenvalue of the tangent stiffness / m) (cf. the Jacobian (2.17)).
    """
    xe, ye = static_equilibrium(p, theta_c)
    a = theta_c + 2 * np.pi * np.arange(p.n_elements) / p.n_elements
    c, s = np.cos(a), np.sin(a)
    d = xe * c + ye * s - p.clearance_m
    on = d > 0
    g = p.n_exp * p.k * d[on] ** (p.n_exp - 1.0)
    kk = np.array([[np.sum(g * c[on] ** 2), np.sum(g * c[on] * s[on])],
                   [np.sum(g * c[on] * s[on]), np.sum(g * s[on] ** 2)]])
    return float(np.sqrt(max(np.linalg.eigvalsh(kk).max(), 0.0) / p.mass_kg))


class Simulator:
    """
    Streaming form of ``simulate()`` for the node.

    Parameters
    ----------
    scenario : Scenario

    """

    def __init__(self, scenario: Scenario = Scenario(),
                 fault_model: fl.FaultModel = fl.FaultModel()):
        self.fm = fault_model
        self._ref_cache: dict = {}
        self._configure(scenario, reset_state=True)
        self._run_transient()

    # ------------------------------------------------------------------ setup
    def _configure(self, s: Scenario, reset_state: bool):
        self.scenario = s
        self.bearing = s.resolved_bearing()
        self.params = model_params(s)
        self.co, self.so = self.params.offsets()
        self.decim = s.n_substeps(natural_frequency_max(self.params))
        self.fs = float(s.sample_rate_hz)
        self.h = 1.0 / (self.fs * self.decim)
        if reset_state:
            self.time = 0.0
            self.shaft_angle = 0.0
            self.cage_angle = 0.0
            xe, ye = static_equilibrium(self.params, 0.0)
            self.state = np.array([xe, 0.0, ye, 0.0])
            self._slip_rng = np.random.default_rng([int(s.seed), 3])
            self._pending = []          # pulses (start, amp, dx, dy) still acting
            self._next_pulse = None
        self._sensor_cfg = SensorConfig(sample_rate_hz=self.fs, decimation=SENSOR_OVERSAMPLING,
                                        resonance_hz=s.sensor_resonance_hz)
        old = getattr(self, 'sensor', None)
        self.sensor = SensorState(self._sensor_cfg, 0.0, s.seed)
        if old is not None and old.sos.shape == self.sensor.sos.shape \
                and old.cfg == self._sensor_cfg:
            self.sensor.zi = old.zi
            self.sensor.rng = old.rng
        self._ref_rms = None
        if s.fault != 'none' or s.noise_snr_db is not None:
            self._ref_rms = self.reference_rms()
        self.sensor.noise_std = noise_std_for_snr(self._ref_rms or 0.0, s.noise_snr_db)
        self._configure_background(s, reset_state)

    def _configure_background(self, s: Scenario, reset_state: bool):
        """
        Set up the machine background.

        Machine background at the sensor's input rate; its streams and phases carry
        over run-time changes that leave it, the rate and the seed alone.
        """
        old = getattr(self, '_bg', None)
        fs_in = self.fs * SENSOR_OVERSAMPLING
        if s.background is None:
            self._bg = None
        elif reset_state or old is None or old.bg != s.background or old.fs != fs_in \
                or old.seed != s.seed:
            self._bg = BackgroundState(s.background, fs_in, s.seed)

    def _run_transient(self):
        s = self.scenario
        n = int(round(s.transient_s * self.fs))
        if n > 0:
            self.time = -n / self.fs
            self._advance(n, allow_faults=False)
        self.time = 0.0
        self.sample_index = 0
        self._t_base = 0.0

    def reference_rms(self) -> float:
        """
        Return the RMS of the healthy vertical acceleration.

        RMS of the healthy vertical acceleration for the current speed and structure
        (reference for the fault pulse amplitude, section 4.2.1, and for the SNR).
        """
        s = self.scenario
        key = (s.bearing, s.speed_rpm if s.speed_profile is None else s.speed_profile,
               s.clearance_um, s.damping, s.radial_load_n, s.mass_kg, s.sample_rate_hz,
               s.substeps, s.max_step_s)
        if key not in self._ref_cache:
            healthy = replace(s, fault='none', noise_snr_db=None, imbalance_gm=0.0,
                              misalignment=0.0, degradation=None, sensor_resonance_hz=None,
                              transient_s=0.5, background=None)
            ref = Simulator(healthy)
            _, a = ref.step(int(round(0.5 * s.sample_rate_hz)))
            y = a[:, 1] - a[:, 1].mean()
            self._ref_cache[key] = max(float(np.sqrt(np.mean(y * y))), 1e-3)
        return self._ref_cache[key]

    # --------------------------------------------------------------- run-time
    def update(self, **changes):
        """
        Change scenario fields at run time; the motion continues.

        Structural changes (bearing, clearance, damping, load, mass) keep the state
        (a new bearing restarts from its equilibrium); a new seed restarts the random
        streams; a fault change restarts the pulse train at the current time.
        """
        if not changes:
            return self.scenario
        if 'speed_rpm' in changes and 'speed_profile' not in changes:
            changes['speed_profile'] = None
        new = replace(self.scenario, **changes)      # validates
        reset = 'bearing' in changes and new.resolved_bearing() != self.bearing
        time, shaft, cage, idx, base = (self.time, self.shaft_angle, self.cage_angle,
                                        self.sample_index, self._t_base)
        state = self.state.copy()
        old_eq = static_equilibrium(self.params, 0.0)
        if 'sample_rate_hz' in changes or 'substeps' in changes:
            base, idx = time, 0
        self._configure(new, reset_state=reset)
        self.time, self.shaft_angle, self.cage_angle = time, shaft, cage
        self.sample_index, self._t_base = idx, base
        if reset:
            self.state = np.array([0.0, 0.0, self.state[2], 0.0])
        else:
            if any(k in changes for k in _STRUCTURAL):
                # keep the deviation from equilibrium, not the absolute position, so a
                # smaller clearance or a larger load does not start with a huge overlap
                new_eq = static_equilibrium(self.params, 0.0)
                state[0] += new_eq[0] - old_eq[0]
                state[2] += new_eq[1] - old_eq[1]
            self.state = state
        if 'seed' in changes:
            self._slip_rng = np.random.default_rng([int(new.seed), 3])
            self.sensor.rng = np.random.default_rng([int(new.seed), 7])
        if any(k in changes for k in ('fault', 'fault_onset_s', 'bearing', 'speed_rpm',
                                      'speed_profile', 'seed')):
            self._next_pulse = None
        return new

    # ------------------------------------------------------------------ stepping
    def step(self, n_samples: int):
        """
        Advance by ``n_samples`` output samples.

        Returns
        -------
        t : (n,) sample times (s)
        acc : (n, 3) acceleration, m/s^2 (x horizontal, y vertical up, z axial)

        """
        n = int(n_samples)
        idx = self.sample_index + np.arange(n)
        t = self._t_base + idx / self.fs
        acc = self._advance(n, allow_faults=True)
        self.sample_index += n
        self.time = self._t_base + self.sample_index / self.fs
        return t, acc

    def _grid(self, n_int: int):
        """Half-step time grid, shaft angle, cage angle and shaft speed for the chunk."""
        s = self.scenario
        tg = self.time + 0.5 * self.h * np.arange(2 * n_int + 1)
        rpm = s.speed_at(tg)
        w = rpm * (2.0 * np.pi / 60.0)
        if s.speed_profile is None:
            shaft = self.shaft_angle + w[0] * (tg - tg[0])
        else:
            shaft = self.shaft_angle + np.concatenate(
                ([0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * (0.5 * self.h))))
        cage = self.cage_angle + self.bearing.cage_ratio * (shaft - self.shaft_angle)
        return tg, shaft, cage, w, rpm

    def _pulses(self, tg, shaft, cage, rpm):
        """
        Defect pulse train forces on the half-step grid (section 4.2.1).

        Pulse rates: BPFI (inner), BPFO (outer) and 2 x BSF (ball). A spall on a ball
        strikes the inner and the outer race once each per revolution of the ball about
        its own axis, so its impacts come at twice the ball spin frequency
        ``bearings.FaultFrequencies.bsf`` = D_m f_s / (2 D_b) (1 - (D_b/D_m cos a)^2);
        the thesis's printed BSF of (5.4), D_m f_s / D_b (1 - ...), is this impact rate.
        """
        s = self.scenario
        fx = np.zeros_like(tg)
        fy = np.zeros_like(tg)
        width = max(self.fm.pulse_s, 3.0 * self.h)
        t_end = tg[-1]
        if s.fault != 'none':
            if self._next_pulse is None:
                self._next_pulse = max(self.time, s.fault_onset_s)
            p = self.params
            half = fl.load_zone_half_angle(p.clearance_m, p.load_n, p.k, p.n_exp)
            sev = fl.severity_factor(s.fault_severity, s.defect_size_mm, self.fm)
            a0 = sev * self._ref_rms * p.mass_kg
            while self._next_pulse <= t_end:
                tp = self._next_pulse
                r = float(np.interp(tp, tg, rpm))
                ff = self.bearing.fault_frequencies(r)
                # a ball spall meets both races once per ball revolution: 2 x BSF
                f = {'inner': ff.bpfi, 'outer': ff.bpfo, 'ball': 2.0 * ff.bsf}[s.fault]
                if f <= 1e-6:
                    self._next_pulse = t_end + self.h
                    break
                if tp >= s.fault_onset_s:
                    if s.fault == 'outer':
                        ang = -0.5 * np.pi
                    elif s.fault == 'inner':
                        ang = float(np.interp(tp, tg, shaft)) - 0.5 * np.pi
                    else:
                        ang = float(np.interp(tp, tg, cage))
                    mod = float(fl.load_zone_modulation(ang, half, p.n_exp,
                                                        self.fm.unloaded_fraction))
                    deg = 1.0 if s.degradation is None else float(s.degradation.factor(tp))
                    self._pending.append((tp, a0 * mod * deg, -math.cos(ang), -math.sin(ang)))
                gap = (1.0 / f) * (1.0 + self.fm.slip_std * self._slip_rng.standard_normal())
                self._next_pulse = tp + max(gap, 0.5 / f)
        if self._pending:
            st, am, dx, dy = (np.array(v) for v in zip(*self._pending))
            fx, fy = fl.half_sine_pulses(tg, st, am, dx, dy, width)
            self._pending = [q for q in self._pending if q[0] + width > t_end]
        return fx, fy

    def _advance(self, n: int, allow_faults: bool):
        s = self.scenario
        n_int = n * self.decim
        if n == 0:
            return np.zeros((0, 3))
        tg, shaft, cage, w, rpm = self._grid(n_int)
        qx = np.zeros_like(tg)
        qy = np.zeros_like(tg)
        qz = np.zeros_like(tg)
        if s.imbalance_gm > 0:
            ix, iy = fl.imbalance_force(shaft, w, s.imbalance_gm)
            qx += ix
            qy += iy
        if s.misalignment > 0:
            mx, my, mz = fl.misalignment_force(shaft, s.misalignment, s.misalignment_type, self.fm)
            qx += mx
            qy += my
            qz += mz
        if allow_faults and s.fault != 'none':
            px, py = self._pulses(tg, shaft, cage, rpm)
            qx += px
            qy += py
        p = self.params
        acc_int = np.empty((n_int, 3))
        dummy = np.empty((1, 4))
        # the kernel writes ax, ay into the first two columns
        rk4_chunk(self.state, self.h, n_int, np.cos(cage), np.sin(cage), qx, qy,
                  self.co, self.so, p.k, p.n_exp, p.clearance_m, p.mass_kg, p.damping,
                  p.load_n, acc_int, dummy, False)
        np.divide(qz[:-1:2], p.mass_kg, out=acc_int[:, 2])
        self.shaft_angle = float(shaft[-1] % (2 * np.pi))
        self.cage_angle = float(cage[-1] % (2 * np.pi))
        j = self.decim // SENSOR_OVERSAMPLING
        a_in = acc_int[::j] if j > 1 else acc_int
        if self._bg is not None:
            # the background's own array takes the sum (x + y == y + x exactly)
            bg = self._bg.step(shaft[:-1:2][::j] - shaft[0], shaft[-1] - shaft[0])
            bg += a_in
            a_in = bg
        return self.sensor.process(a_in)
