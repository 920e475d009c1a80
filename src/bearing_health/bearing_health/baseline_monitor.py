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
The default health mode: the two-sided verdict and the remaining life of one bearing.

One index vector in, one :class:`~bearing_msgs_py.health.HealthReport` out, as
:class:`bearing_health.engine.HealthEngine` does for the thesis modes:

1. :class:`~bearing_health.verdict_engine.VerdictEngine` learns the healthy condition of
   each speed and judges the window (``verdict.decide``, then its hysteresis);
2. :class:`~bearing_health.degradation.RulEstimator` steps on every usable window; its
   remaining life is published only once the verdict's baseline is learned (a life
   estimated against a baseline still being learned would be a guess);
3. the report: level and message of the verdict (``verdict.describe``, the verdict's
   word first), the index values, the novelty and its limit, the line evidence, the ISO
   zone, the remaining life and the count of returns to Normal;
4. the state of both (``to_dict``) in the bearing's state file after every window.

:meth:`BaselineMonitor.relearn` forgets a learned baseline on an operator's word (a
settled signature, a new speed met during an alarm, a replaced bearing).

No rclpy: the node is a thin layer over this class.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math

from bearing_msgs_py.health import HealthReport, Level, verdict_message
from bearing_msgs_py.schema import CORE_INDEX_NAMES, STATUS_TEXT, WindowStatus

from .degradation import NO_DEGRADATION, packaged_prior_path, PrognosisPrior, RulEstimator
from .engine import HealthResult
from .state import load_mode_state, refuse_content, save_state
from .verdict import describe, Verdict
from .verdict_engine import VerdictEngine, VerdictEngineConfig

MODE = 'baseline'
# The state (the learning windows of the baselines, of the remaining life's health index)
# is written at most once per this much window time, and at once when the level or the
# learned bins change: with 1 s windows a file of megabytes is not rewritten every second,
# and a kill -9 loses at most this much learning, never an alarm state.
PERSIST_EVERY_S = 10.0
RUL_LEARNING = 'n/a (learning the baseline)'
ZONE_TEXT = {1: 'A', 2: 'B', 3: 'C', 4: 'D'}


@dataclass(frozen=True)
class MonitorConfig:
    """
    Settings of the default mode (the node's parameters map onto these).

    Parameters
    ----------
    bearing_id, hardware_id : str
        ``name`` and ``hardware_id`` of the reports; the id also names the state file.
    verdict : VerdictEngineConfig
        Baseline learning (speed bins, learning time, minimum windows, false-alarm
        rate), the decision constants and the hysteresis; each checks its fields.
    state_dir : str or None
        Folder of the persisted state; ``None`` keeps the state in memory only.

    """

    bearing_id: str = 'bearing'
    hardware_id: str = ''
    verdict: VerdictEngineConfig = field(default_factory=VerdictEngineConfig)
    state_dir: str | None = None


def _fmt(v, nd=4):
    if v is None:
        return 'n/a'
    v = float(v)
    if not math.isfinite(v):
        return 'inf' if v > 0 else ('-inf' if v < 0 else 'nan')
    return f'{v:.{nd}g}'


def _num(indices, key, default=math.nan):
    try:
        v = float(indices.get(key, default))
    except (TypeError, ValueError):
        return default
    return v


class BaselineMonitor:
    """
    Stateful default-mode assessment of one bearing.

    Parameters
    ----------
    config : MonitorConfig
    prior : PrognosisPrior, optional
        The remaining-life model's prior (``None``: no remaining life is estimated).

    """

    def __init__(self, config=MonitorConfig(), prior=None):
        self.config = config
        self.prior = prior
        self.verdict = VerdictEngine(config.verdict)
        self.rul = RulEstimator(prior) if prior is not None else None
        self.last_rul = None
        self.last_level = None
        self.state_problem = None
        self.state_note = None
        self._t_fallback = 0.0
        self._speed = None                # speed of the last window (None: no tachometer)
        self._saved = None                # (window time, level, learned bins) last written
        if config.state_dir:
            self._restore()

    # ------------------------------------------------------------------ persistence
    def _restore(self):
        st = load_mode_state(self.config.state_dir, self.config.bearing_id, MODE,
                             unnamed_mode='thesis engine, state schema 1')
        self.state_problem, self.state_note = st.problem, st.note
        if st.payload is None:
            return
        p = st.payload
        try:
            self.verdict = VerdictEngine.from_dict(p['verdict'], self.config.verdict)
            if self.prior is not None and p.get('rul') is not None:
                self.rul = RulEstimator.from_dict(self.prior, p['rul'])
            self.last_level = p.get('last_level')
            self._t_fallback = float(p.get('t_fallback', 0.0))
        except (AttributeError, KeyError, TypeError, ValueError) as exc:
            self.verdict = VerdictEngine(self.config.verdict)
            self.rul = RulEstimator(self.prior) if self.prior is not None else None
            self.last_level = None
            self.state_problem = refuse_content(st.path, exc)

    def _persist(self, t=None):
        if not self.config.state_dir:
            return
        key = (self.last_level, sum(b.model is not None for b in self.verdict.baseline.bins))
        if (t is not None and self._saved is not None and self._saved[1:] == key
                and 0.0 <= t - self._saved[0] < PERSIST_EVERY_S):
            return
        self._saved = (t if t is not None else float('-inf'),) + key
        payload = {'mode': MODE, 'verdict': self.verdict.to_dict(),
                   'rul': None if self.rul is None else self.rul.to_dict(),
                   'last_level': self.last_level, 't_fallback': self._t_fallback}
        save_state(self.config.state_dir, self.config.bearing_id, payload)

    @property
    def resumed_windows(self):
        """Learning windows of the resumed baseline (0: a new baseline)."""
        return sum(len(b.rows) for b in self.verdict.baseline.bins)

    # ------------------------------------------------------------------ main entry
    def update(self, indices, t=None):
        """Assess one window (``indices`` decoded by ``convert.msg_to_indices``)."""
        t = _num(indices, 'window_end_s') if t is None else float(t)
        if not math.isfinite(t):
            t = self._t_fallback
        self._t_fallback = t + 1.0
        window_s = _num(indices, 'window_s')
        if not (math.isfinite(window_s) and window_s > 0):
            window_s = 1.0
        speed = _num(indices, 'speed_rpm')
        speed = speed if math.isfinite(speed) and speed > 0 else None
        self._speed = speed
        sensor_problem = _sensor_problem(indices)
        result = self.verdict.update(indices, t, window_s, speed, sensor_problem)
        usable = result.verdict not in (Verdict.SENSOR_FAULT,)
        if self.rul is not None and usable:
            self.last_rul = self.rul.step(t, indices)
        values = self._values(indices, result)
        return self._emit(result, values, t=t)

    def relearn(self, all_speeds=False):
        """
        Forget the baseline of the last window's speed and learn it again; return what was done.

        With ``all_speeds`` (a replaced bearing) every speed's baseline and the remaining
        life's history are forgotten. The level, its hysteresis and a held location start
        afresh either way; the state file is written at once.
        """
        speed = None if all_speeds else self._speed
        bins = self.verdict.baseline.bins
        had = bool(bins) if speed is None else self.verdict.baseline.find(speed) is not None
        self.verdict.relearn(speed)
        if all_speeds and self.prior is not None:
            self.rul, self.last_rul = RulEstimator(self.prior), None
        self._persist()
        where = 'every speed' if speed is None else f'{speed:.0f} rpm'
        done = f'forgot the baseline of {where}' if had else f'nothing learned yet at {where}'
        return f'{done}; learning from the next window'

    def stale(self, silence_s):
        """Report STALE after ``silence_s`` seconds without index vectors."""
        result = self.verdict.stale(silence_s)
        return self._emit(result, {'silence_s': _fmt(silence_s)}, persist=False)

    # ------------------------------------------------------------------ report
    def _emit(self, result, values, persist=True, t=None):
        level = Level(int(result.level))
        changed = self.last_level is None or int(level) != int(self.last_level)
        self.last_level = int(level)
        if self.state_problem:
            values['state_file_problem'] = self.state_problem
        if self.state_note:
            values['state_file_note'] = self.state_note
        # describe() leads with the verdict's value (and a baseline_shift's level): the
        # report's own word replaces it, the rest keeps its order of importance
        rest = describe(result).partition(': ')[2]
        rep = HealthReport(level=level, name=self.config.bearing_id,
                           message=verdict_message(result.verdict.value, rest),
                           hardware_id=self.config.hardware_id or self.config.bearing_id,
                           values=values, verdict=result.verdict.value)
        if persist:
            self._persist(t)
        return HealthResult(rep, changed, raw=result.raw)

    def _values(self, indices, r):
        values = {}
        if r.raw is not None and r.raw is not r.verdict:
            values['raw_verdict'] = r.raw.value
        for name in CORE_INDEX_NAMES:
            if name in indices and name not in ('fault_location', 'iso_zone'):
                values[name] = _fmt(_num(indices, name))
        # window_end_s: epoch seconds to the microsecond (10 digits would be whole seconds)
        for name, nd in (('window_end_s', 16), ('window_s', 10), ('speed_rpm', 10)):
            if name in indices:
                values[name] = _fmt(_num(indices, name), nd)
        values['window_status'] = _status_text(indices)
        values['iso_zone'] = ZONE_TEXT.get(r.zone, 'n/a')
        if math.isfinite(r.novelty):
            values['novelty'] = _fmt(r.novelty)
        if math.isfinite(r.threshold):
            values['novelty_limit'] = _fmt(r.threshold)
            values['false_alarm_rate'] = _fmt(self.config.verdict.baseline.false_alarm_rate)
        # a location only with a Warning or Damage; a window the hysteresis held says its own
        alarm = r.verdict in (Verdict.WARNING, Verdict.DAMAGE)
        values['suspected_location'] = (r.location if alarm else None) or 'none'
        if alarm and r.location_age:
            values['location_held_windows'] = str(r.location_age)
        if r.location and not alarm:
            values['raw_location'] = r.location
        for k, v in r.evidence:
            key = k if k.startswith('line_rise_db_') else f'{k}_z'
            values.setdefault(key, _fmt(v))
        if r.speed_bin_rpm is not None:
            values['speed_bin_rpm'] = _fmt(r.speed_bin_rpm, 6)
        if r.verdict is Verdict.LEARNING or (r.verdict is Verdict.BASELINE_SHIFT
                                             and r.windows_missing + r.seconds_missing > 0):
            values['baseline_state'] = (f'learning: {r.windows_missing} windows and '
                                        f'{r.seconds_missing:.0f} s to go')
            values['baseline_windows_missing'] = str(int(r.windows_missing))
            values['baseline_seconds_missing'] = _fmt(r.seconds_missing, 6)
        elif r.n_independent:
            values['baseline_state'] = f'learned from {r.n_independent} windows'
        values['returns_to_normal'] = str(int(r.returns_to_normal))
        values.update(self._rul_values(r))
        values['threshold_mode'] = MODE
        return values

    def _rul_values(self, r):
        learned = self.verdict.baseline.any_learned() and r.verdict is not Verdict.LEARNING
        none = {'rul_s': 'n/a', 'rul_low_s': 'n/a', 'rul_high_s': 'n/a'}
        if self.rul is None:
            return {**none, 'rul': 'n/a (no remaining-life model)'}
        if not learned:
            return {**none, 'rul': RUL_LEARNING}
        res = self.last_rul
        if res is None or math.isnan(res.rul_s):
            return {**none, 'rul': NO_DEGRADATION,
                    'health_index': _fmt(None if res is None else res.hi)}
        return {'rul_s': _fmt(res.rul_s), 'rul_low_s': _fmt(res.rul_low_s),
                'rul_high_s': _fmt(res.rul_high_s), 'rul': res.words,
                'health_index': _fmt(res.hi)}


def _status_text(indices):
    try:
        return STATUS_TEXT.get(WindowStatus(int(_num(indices, 'status', 0))), 'unknown')
    except (ValueError, OverflowError):
        return f'unknown status code {indices.get("status")!r}'


def _sensor_problem(indices):
    """Why a window cannot be judged, beyond its status code (None: usable)."""
    status = _status_text(indices)
    code = _num(indices, 'status', 0)
    if code != WindowStatus.OK:
        dur = _num(indices, 'status_duration_s')
        return status + (f' for {dur:.1f} s' if math.isfinite(dur) and dur > 0 else '')
    return None


def load_prior(path):
    """Return the remaining-life prior of ``path`` ('' = the packaged one, 'none' = no RUL)."""
    if path == 'none':
        return None
    return PrognosisPrior.load(path or packaged_prior_path())
