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
The verdict of one window: a decision step (:func:`decide`) and its words (:func:`describe`).

The decision never assumes an index's direction of change. It reads

* the joint novelty score of :mod:`condition_baseline` against its Warning limit
  (calibrated to a stated false-alarm rate per window);
* the envelope defect lines, in two roles. Detection (a line alone raises a Warning):
  the line stands over its local floor (``line_floor_db``) and over its own baseline
  (rise >= ``line_rise_db`` and z >= ``line_z``) with at least ``min_harmonics``
  harmonics. Location (which defect, once the novelty score already says the bearing is
  not healthy): of the lines over their floor with ``min_harmonics`` harmonics that rose
  at least ``line_rise_db`` over their baseline median, the one that rose most, without
  the z test (see :func:`located_lines`);
* the ISO 20816-3 zone of the velocity RMS: zone D is Damage whatever the baseline says.

Rules, in order (the first that applies wins):

1. sensor_fault: the window is flagged bad, or an index of the score is unusable.
2. damage: ISO zone D.
3. learning / baseline_shift: the speed's bin is still learning (baseline_shift when
   other speeds are learned: a new operating condition, not a fault).
4. baseline_shift: the score exceeds the Warning limit, an energy-like index fell by at
   least ``shift_z`` robust spreads, NO tracked index (energy or shape) rose by that much
   and no line is named: the signature settled below its baseline (run-in). A fault adds
   energy or impulsiveness somewhere, so a change made only of falls is not read as one.
   Level OK, or WARN when the score also exceeds the Damage limit (a drop that large is
   worth a look at the sensor).
5. damage: score >= ``damage_factor**2`` x limit, or a named line >= ``line_damage_db``
   over its baseline.
6. warning: score >= limit, or a named line.
7. normal.

The location of rules 5-6 is the strongest detected line, else (when the score is over
its limit) the strongest located line; a normal window never names a location.
"""

from __future__ import annotations

from dataclasses import dataclass
import enum
import math

from bearing_msgs_py.health import Level

ISO_ZONE_D = 4
ZONE_D_REASON = 'ISO 20816-3 zone D'
UNSEEN_SPEED_REASON = 'speed not learned'
SETTLED_REASON = 'signature settled below its baseline'
LINE_TEXT = {'bpfo': ('outer race', 'BPFO'), 'bpfi': ('inner race', 'BPFI'),
             'bsf2': ('rolling element', '2xBSF'), 'bsf': ('rolling element', 'BSF')}


class Verdict(str, enum.Enum):
    """What the monitor says about one bearing."""

    LEARNING = 'learning'
    NORMAL = 'normal'
    WARNING = 'warning'
    DAMAGE = 'damage'
    SENSOR_FAULT = 'sensor_fault'
    BASELINE_SHIFT = 'baseline_shift'
    STALE = 'stale'


# Bearing severity of each verdict for the hysteresis (None: not about the bearing).
SEVERITY = {Verdict.NORMAL: 0, Verdict.WARNING: 1, Verdict.DAMAGE: 2}


@dataclass(frozen=True)
class VerdictConfig:
    """
    Constants of the decision; each is chosen a priori (docs/bearing_health.md).

    Parameters
    ----------
    damage_factor : float
        Damage when the novelty DISTANCE is this many times the Warning distance. 2: the
        step from zone boundary B/C to A/B in ISO 20816-3 (2.8 / 1.4 mm/s), the usual
        6 dB between an alert and a danger level.
    line_floor_db : float
        A defect line must stand this far over its local floor to be named. 10 dB: in a
        noise-only envelope spectrum a Rayleigh bin exceeds its median by 10 dB with
        probability exp(-(3.16 x 1.177)^2 / 2) ~ 1e-3.
    line_rise_db : float
        ... and rise this much over its baseline median (10 dB: 3.2 x its amplitude).
    line_z : float
        ... and by this many of its baseline's robust spreads.
    min_harmonics : int
        ... and at least this many of its first harmonics must stand out.
    line_damage_db : float
        A named line this far over its baseline (20 dB: ten times its amplitude) is Damage.
    shift_z : float
        Robust spreads an energy-like index must fall for a settled signature.
    locate_on_novelty : bool
        When the score is over its limit, name the location from the lines without the
        z test (:func:`located_lines`). False: only detected lines name a location.

    """

    damage_factor: float = 2.0
    line_floor_db: float = 10.0
    line_rise_db: float = 10.0
    line_z: float = 3.0
    min_harmonics: int = 2
    line_damage_db: float = 20.0
    shift_z: float = 3.0
    locate_on_novelty: bool = True

    def __post_init__(self):
        for k in ('damage_factor', 'line_floor_db', 'line_rise_db', 'line_z', 'line_damage_db',
                  'shift_z'):
            v = getattr(self, k)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f'{k} must be positive, got {v!r}')
        if self.damage_factor <= 1:
            raise ValueError('damage_factor must be > 1')
        if self.min_harmonics < 1:
            raise ValueError('min_harmonics must be >= 1')


@dataclass(frozen=True)
class VerdictResult:
    """One window's verdict; :func:`describe` turns it into the message."""

    verdict: Verdict
    level: Level
    reasons: tuple = ()                  # short phrases, most important first
    evidence: tuple = ()                 # (name, value) pairs for the key-values
    location: str | None = None          # 'outer race', ... or None
    novelty: float = float('nan')        # squared distance
    threshold: float = float('nan')      # its Warning limit
    zone: int | None = None              # ISO 20816-3 zone 1-4
    windows_missing: int = 0
    seconds_missing: float = 0.0
    n_independent: int = 0               # baseline windows the limit rests on
    speed_bin_rpm: float | None = None
    returns_to_normal: int = 0           # after a first Warning (set by the engine)
    location_age: int = 0                # windows since a held location's line was seen
    raw: Verdict | None = None           # before hysteresis (set by the engine)

    def __post_init__(self):
        if LEVEL_OF[self.verdict] is not None and self.level != LEVEL_OF[self.verdict]:
            raise ValueError(f'{self.verdict.value} cannot have level {self.level.name}')
        if self.verdict is Verdict.BASELINE_SHIFT and self.level not in (Level.OK, Level.WARN):
            raise ValueError('baseline_shift is OK or WARN')


# Fixed level of each verdict (None: baseline_shift, OK or WARN as decided).
LEVEL_OF = {Verdict.LEARNING: Level.OK, Verdict.NORMAL: Level.OK, Verdict.WARNING: Level.WARN,
            Verdict.DAMAGE: Level.ERROR, Verdict.SENSOR_FAULT: Level.WARN,
            Verdict.BASELINE_SHIFT: None, Verdict.STALE: Level.STALE}


@dataclass(frozen=True)
class LineFinding:
    """A defect line that stands out over its baseline."""

    name: str
    rise_db: float
    z: float
    harmonics: int


def named_lines(model, indices, config):
    """Defect lines that stand out over their baseline, strongest rise first."""
    return _lines(model, indices, config, config.line_z)


def located_lines(model, indices, config):
    """
    Defect lines that say WHICH defect, once the novelty score has said there is one.

    Detection and location are different questions. Detection (:func:`named_lines`)
    must keep the healthy false-alarm rate, so a line has to stand ``line_z`` of its own
    baseline's spreads above the baseline median. That spread is estimated from the
    healthy windows, often only a handful, and a healthy line's prominence scatters more
    than noise alone explains (the demodulation band moves between windows): in a
    noise-only envelope spectrum one window's prominence (the largest of the ~5 bins of
    the search interval over the median floor; chi-squared(2) bin powers) has a spread of
    about 2.3 dB, while healthy records show 5-7 dB, so the z test can ask for a line
    20 dB over its median before it counts. Once the score has rejected the healthy
    model, the question is only which line carries the change; the z test is dropped
    and the conditions that keep a chance line out stay:

    * over its local floor by ``line_floor_db`` (a noise bin: probability ~1e-3),
    * with at least ``min_harmonics`` harmonics over their floors (a periodic defect
      repeats at its harmonics, noise does not),
    * risen by at least ``line_rise_db`` over its baseline median (a line the healthy
      machine already had, e.g. a background tone, is not named); 10 dB is four times
      the 2.3 dB noise-only spread of one window's prominence.

    The strongest rise wins. Returns :class:`LineFinding` s, strongest first.
    """
    return _lines(model, indices, config, -math.inf)


def _lines(model, indices, config, min_z):
    out = []
    for name, (rise, z) in model.line_rise(indices).items():
        try:
            h = int(float(indices.get('line_harmonics_' + name, 0)))
        except (TypeError, ValueError):
            h = 0
        level = model.line_median[name] + rise
        if (level >= config.line_floor_db and rise >= config.line_rise_db
                and z >= min_z and h >= config.min_harmonics):
            out.append(LineFinding(name, rise, z, h))
    return sorted(out, key=lambda f: -f.rise_db)


def _zone(indices):
    try:
        z = float(indices.get('iso_zone', float('nan')))
    except (TypeError, ValueError):
        return None
    return int(z) if math.isfinite(z) and 1 <= z <= 4 else None


def _moves(z, limit):
    """Phrases for the indices that moved at least ``limit`` spreads, largest first."""
    big = sorted(((k, v) for k, v in z.items() if abs(v) >= limit), key=lambda kv: -abs(kv[1]))
    return tuple(f'{k} {"up" if v > 0 else "down"} {abs(v):.1f}σ' for k, v in big)


def decide(status, indices, config=VerdictConfig(), sensor_problem=None, energy_names=None):
    """
    Return the raw verdict of one window (before hysteresis).

    Parameters
    ----------
    status : condition_baseline.BinStatus
        The window's speed bin, after the window was offered to the baseline.
    indices : dict
        The window's index vector.
    config : VerdictConfig
        Constants of the decision.
    sensor_problem : str or None
        Why the window is not usable (window status, from the feature node), or None.
    energy_names : tuple of str, optional
        Energy-like indices for the settled-signature rule (default: the baseline's).

    Returns
    -------
    VerdictResult

    """
    zone = _zone(indices)
    common = {'zone': zone, 'speed_bin_rpm': status.centre_rpm}
    if sensor_problem:
        return VerdictResult(Verdict.SENSOR_FAULT, Level.WARN, (sensor_problem,), **common)
    if zone == ISO_ZONE_D:
        return VerdictResult(Verdict.DAMAGE, Level.ERROR,
                             (ZONE_D_REASON,), _velocity(indices), **common)
    if not status.learned:
        miss = {'windows_missing': status.windows_missing,
                'seconds_missing': status.seconds_missing}
        if status.new_bin:
            return VerdictResult(Verdict.BASELINE_SHIFT, Level.OK,
                                 (UNSEEN_SPEED_REASON, 'learning its own baseline'),
                                 **miss, **common)
        return VerdictResult(Verdict.LEARNING, Level.OK, (), **miss, **common)
    model = status.model
    d2 = model.novelty(indices)
    if not math.isfinite(d2):
        missing = [k for k in model.names if model.log_vector({k: indices.get(k)}) is None]
        return VerdictResult(Verdict.SENSOR_FAULT, Level.WARN,
                             (f'unusable {", ".join(missing) or "indices"}',), **common)
    thr = model.threshold
    z = model.robust_z(indices)
    lines = named_lines(model, indices, config)
    ev = tuple((k, round(v, 2)) for k, v in z.items())
    ev += tuple((f'line_rise_db_{n}', round(r, 1))
                for n, (r, _) in model.line_rise(indices).items())
    base = dict(novelty=d2, threshold=thr, n_independent=model.n_independent, evidence=ev,
                **common)
    damage_limit = config.damage_factor ** 2 * thr
    energy = [k for k in (energy_names or _energy(model)) if k in z]
    if (d2 >= thr and not lines and energy
            and any(z[k] <= -config.shift_z for k in energy)
            and all(v < config.shift_z for v in z.values())):
        level = Level.WARN if d2 >= damage_limit else Level.OK
        reasons = (SETTLED_REASON,) + _moves(z, config.shift_z)
        return VerdictResult(Verdict.BASELINE_SHIFT, level, reasons, **base)
    where = lines
    if not where and config.locate_on_novelty and d2 >= thr:
        where = located_lines(model, indices, config)
    location = LINE_TEXT.get(where[0].name, (where[0].name, where[0].name))[0] if where else None
    line_words = tuple(
        f'{LINE_TEXT.get(f.name, (f.name, f.name))[1]} line {f.rise_db:.0f} dB over baseline, '
        f'{f.harmonics} harmonics' for f in where[:1])
    moves = _moves(z, config.shift_z)
    if d2 >= damage_limit or (lines and lines[0].rise_db >= config.line_damage_db):
        return VerdictResult(Verdict.DAMAGE, Level.ERROR, line_words + moves, location=location,
                             **base)
    if d2 >= thr or lines:
        return VerdictResult(Verdict.WARNING, Level.WARN, line_words + moves, location=location,
                             **base)
    return VerdictResult(Verdict.NORMAL, Level.OK, (), **base)


def _energy(model):
    return tuple(k for k in model.median if k in ('rms', 'peak', 'macw', 'velocity_rms'))


def _velocity(indices):
    v = indices.get('velocity_rms')
    return (('velocity_rms', v),) if v is not None else ()


def _duration(s):
    if s >= 90:
        return f'{s / 60:.0f} min'
    return f'{s:.0f} s'


def describe(r):
    """
    Return the message of a verdict: its word first, the most important words next.

    ``ros2 topic echo`` cuts strings at 128 characters, so the verdict, the location and
    the strongest evidence come first and the numbers of the limit last.
    """
    head = r.verdict.value
    if r.verdict is Verdict.BASELINE_SHIFT:
        head += f' ({r.level.name})'
    parts = []
    if r.verdict is Verdict.LEARNING or (r.verdict is Verdict.BASELINE_SHIFT
                                         and UNSEEN_SPEED_REASON in r.reasons):
        where = f' at {r.speed_bin_rpm:.0f} rpm' if r.speed_bin_rpm else ''
        todo = f'{r.windows_missing} windows' if r.windows_missing else ''
        if r.seconds_missing > 0:
            todo += (' and ' if todo else '') + _duration(r.seconds_missing)
        if r.verdict is Verdict.BASELINE_SHIFT:
            parts.append(f'speed{where} not learned; learning its own baseline')
        else:
            parts.append(f'baseline{where}')
        parts.append(f'{todo or "nothing"} to go')
    elif r.verdict in (Verdict.DAMAGE, Verdict.WARNING) and r.location:
        parts.append(f'{r.location}: {r.reasons[0]}')
        parts.extend(r.reasons[1:3])
    else:
        parts.extend(r.reasons[:3])
    if math.isfinite(r.novelty) and math.isfinite(r.threshold) and r.threshold > 0:
        parts.append(f'novelty {math.sqrt(r.novelty / r.threshold):.1f}x limit')
    if r.zone is not None and ZONE_D_REASON not in r.reasons:     # said once
        parts.append(f'ISO zone {"ABCD"[r.zone - 1]}')
    if r.verdict is Verdict.BASELINE_SHIFT:
        parts.append('relearn offered')
    if r.returns_to_normal:
        parts.append(f'{r.returns_to_normal} returns to normal')
    if math.isfinite(r.threshold):
        parts.append(f'limit from {r.n_independent} windows')
    return f'{head}: ' + '; '.join(parts) if parts else head
