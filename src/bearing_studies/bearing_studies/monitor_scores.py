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
Scores of the two-sided verdict (``bearing_health.verdict_engine``) on real bearings.

``ros2 run bearing_studies score_monitor`` computes the index vector of every window of the
CWRU and PRONOSTIA recordings with ``bearing_features.indices.compute_indices`` (the
function the feature node calls), runs them through ``VerdictEngine`` with the module
defaults, and writes the tables to ``docs/generated/monitor_scores.md``. The hand-written
account (why the rules are what they are, what was decided before and after seeing these
numbers) is in ``docs/bearing_health.md``, "The two-sided verdict on real bearings".

Protocol (nothing is fitted to the scored records):

* CWRU, drive end, 1 s windows at 12 kHz. The healthy record ``normal_0_97`` (48 kHz,
  decimated by 4 to 12 kHz, 5.08 s) is cut into windows every 0.25 s. Healthy false
  alarms, leave-one-window-out: for each second k the baseline is learned from the windows
  that do not overlap second k and judges the window starting nearest to k. Faults: the
  baseline from all healthy windows, then each record's non-overlapping 1 s windows in
  time order through a fresh engine, scored from the ``raise_windows``-th window on (after
  the debounce). With 5 s of healthy signal the baseline is finished by command
  (``ConditionBaseline.finish``, ``min_windows = 4``).
* Every CWRU record in the folder is scored, named as the datasets README names them:
  the fault records (12 or 48 kHz, the latter decimated; a record without a speed takes
  the nominal speed of its load) and the other healthy records (``normal_<load>_*``,
  judged against the same baseline like a fault record: every window not Normal is a
  false alarm). Files that are not drive-end records are listed with the reason.
* PRONOSTIA, horizontal axis, each kept 0.1 s burst of every run in the folder in time
  order through one engine with the defaults (baseline over the first 30 min). Reference
  alarm: RMS over 2 x its 30-min mean for 3 bursts in a row.
* ``--cwru-sensor fan_end`` / ``--femto-axis vertical`` score the other accelerometer of
  the same recordings the same way (the drive-end bearing's faults seen from the fan end;
  the other axis of the PRONOSTIA bearing): channels no rule or constant was chosen on,
  written to ``docs/generated/monitor_scores_other_sensors.md`` by default.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
import math
from pathlib import Path
import sys

from bearing_features.characteristic import FaultOrders
from bearing_features.indices import compute_indices, IndexConfig
from bearing_health.condition_baseline import BaselineConfig, ConditionBaseline
from bearing_health.verdict import describe, Verdict
from bearing_health.verdict_engine import VerdictEngine, VerdictEngineConfig
import numpy as np

CWRU_BEARING = 'SKF 6205-2RS'           # the CWRU drive-end bearing (datasets README)
CWRU_FS = 12000.0
CWRU_HEALTHY = 'normal_0_97'
CWRU_HEALTHY_STEP_S = 0.25
# 5 s of healthy CWRU signal: the baseline is finished by command with 4-5 windows.
CWRU_CONFIG = VerdictEngineConfig(baseline=BaselineConfig(learn_s=1e9, min_windows=4))
FEMTO_CONFIG = VerdictEngineConfig()    # the defaults: first 30 min, >= 10 windows
FEMTO_BASELINE_S = 1800.0
REFERENCE_FACTOR = 2.0                  # reference alarm: RMS over 2 x its baseline mean
REFERENCE_RUN = 3                       # ... for this many bursts in a row
EXPECT = {'inner': 'inner race', 'outer': 'outer race', 'ball': 'rolling element'}
INDEX_CONFIG = IndexConfig(cd_workers=1)
GENERATED = Path('docs') / 'generated' / 'monitor_scores.md'
GENERATED_OTHER = Path('docs') / 'generated' / 'monitor_scores_other_sensors.md'
CWRU_SENSORS = ('drive_end', 'fan_end')         # CwruRecord fields
FEMTO_AXES = ('horizontal', 'vertical')         # PRONOSTIA channel names
ZONES = {1: 'A', 2: 'B', 3: 'C', 4: 'D'}   # ISO 20816-3 zones by number


def femto_orders(n=13, d_mm=3.5, pitch_mm=25.6):
    """PRONOSTIA bearing: 13 balls of 3.5 mm on a 25.6 mm pitch, 0 contact angle (README)."""
    r = d_mm / pitch_mm
    return FaultOrders(bpfo=n / 2 * (1 - r), bpfi=n / 2 * (1 + r),
                       bsf=pitch_mm / (2 * d_mm) * (1 - r * r), ftf=0.5 * (1 - r))


def window_indices(x, fs, rpm, bearing):
    """Return the index vector of one window, as the feature node computes it."""
    return compute_indices(x, fs, rpm, bearing=bearing, config=INDEX_CONFIG)


@dataclass(frozen=True)
class CwruFeatures:
    """Index vectors of the CWRU windows."""

    healthy_starts: tuple        # s
    healthy: tuple               # index dicts
    healthy_rpm: float
    records: dict                # name -> RecordWindows
    skipped: tuple = ()          # (file name, why)


@dataclass(frozen=True)
class RecordWindows:
    """Index vectors of one CWRU record's 1 s windows, with what its file says."""

    fault: str
    size_in: float
    rpm: float
    rows: tuple                  # index dicts
    position: int | None = None  # outer-race o'clock
    nominal_speed: bool = False  # the file had no speed of its own


@dataclass(frozen=True)
class FemtoFeatures:
    """Index vectors of one PRONOSTIA run's bursts on one axis."""

    t: tuple                     # burst start, s from the first burst
    rows: tuple
    rpm: float
    burst_s: float


def record_name(path):
    """Return the table name of a CWRU file: ``IR007_0_105`` (12 kHz), ``48k_IR007_0_109``."""
    stem = Path(path).stem
    return stem[len('12k_Drive_End_'):] if stem.startswith('12k_Drive_End_') else \
        stem.replace('_Drive_End_', '_')


def read_cwru_folder(root, healthy=CWRU_HEALTHY, sensor='drive_end'):
    """
    Read every CWRU record in ``root`` at 12 kHz, the baseline record first.

    Returns
    -------
    base : CwruRecord
        The record the baseline is learned from (``healthy``).
    records : list of (str, CwruRecord, numpy.ndarray)
        Table name, record and signal of ``sensor`` (``drive_end`` or ``fan_end``) at
        12 kHz of every other record, fault records and other healthy records alike, by
        file name. A record without a speed of its own takes the nominal speed of its
        load (``record.speed_nominal``).
    skipped : list of (str, str)
        Files that are not drive-end records or lack the sensor, with the reason.

    """
    from bearing_sim.real_data import cwru_files, load_cwru, resample_to

    if sensor not in CWRU_SENSORS:
        raise ValueError(f'sensor must be one of {CWRU_SENSORS}, got {sensor!r}')

    files = cwru_files(Path(root))
    by_stem = {p.stem: p for p in files}
    if healthy not in by_stem:
        raise FileNotFoundError(f'no healthy record {healthy}.mat in {Path(root) / "cwru"}')
    base = load_cwru(by_stem[healthy], nominal_speed=True)
    records, skipped = [], []
    for path in files:
        if path.stem == healthy:
            continue
        try:
            rec = load_cwru(path, nominal_speed=True)
            x = getattr(rec, sensor)
            if not x.size:
                raise ValueError(f'no {sensor} signal in the file')
            x = x if rec.fs == CWRU_FS else resample_to(x, rec.fs, CWRU_FS)
        except ValueError as e:
            skipped.append((path.name, str(e)))
            continue
        records.append((record_name(path), rec, x))
    return base, records, skipped


def cwru_features(datasets, healthy=CWRU_HEALTHY, sensor='drive_end'):
    """Compute the index vectors of the CWRU healthy and fault records on one sensor."""
    from bearing_sim.real_data import resample_to
    base, recs, skipped = read_cwru_folder(Path(datasets), healthy, sensor)
    x = resample_to(getattr(base, sensor), base.fs, CWRU_FS)
    n, step = int(CWRU_FS), int(CWRU_HEALTHY_STEP_S * CWRU_FS)
    starts = range(0, x.size - n + 1, step)
    rows = tuple(window_indices(x[s:s + n], CWRU_FS, base.speed_rpm, CWRU_BEARING)
                 for s in starts)
    records = {}
    for name, rec, y in recs:
        records[name] = RecordWindows(rec.fault, rec.size_in, rec.speed_rpm, tuple(
            window_indices(y[j * n:(j + 1) * n], CWRU_FS, rec.speed_rpm, CWRU_BEARING)
            for j in range(y.size // n)), rec.position, rec.speed_nominal)
    return CwruFeatures(tuple(s / CWRU_FS for s in starts), rows, base.speed_rpm, records,
                        tuple(skipped))


def femto_features(datasets, runs=None, axis='horizontal'):
    """Compute the index vectors of each PRONOSTIA run's bursts on one axis."""
    from bearing_sim.real_data import femto_path, femto_runs, load_femto
    if axis not in FEMTO_AXES:
        raise ValueError(f'axis must be one of {FEMTO_AXES}, got {axis!r}')
    out = {}
    for name in femto_runs(Path(datasets)) if runs is None else runs:
        run = load_femto(femto_path(name, Path(datasets)))
        if axis not in run.channels:
            raise ValueError(f'{name}: no {axis} channel (it has {", ".join(run.channels)})')
        c = run.channels.index(axis)
        t = (run.snapshot_index - run.snapshot_index[0]) * run.snapshot_period_s
        rows = tuple(window_indices(run.acc[k, :, c], run.fs, run.speed_rpm, femto_orders())
                     for k in range(run.acc.shape[0]))
        out[name] = FemtoFeatures(tuple(map(float, t)), rows, float(run.speed_rpm),
                                  run.acc.shape[1] / run.fs)
    return out


def _healthy_baseline(f, keep, config):
    base = ConditionBaseline(config.baseline)
    for s, r in zip(f.healthy_starts, f.healthy):
        if keep(s):
            base = base.update(r, s + 1.0, 1.0, f.healthy_rpm)
    return base.finish(f.healthy_rpm)


def score_cwru(f, config=CWRU_CONFIG):
    """
    Healthy leave-one-window-out and per-record scores of the CWRU windows.

    Returns
    -------
    dict
        ``healthy``: one dict per left-out second (raw verdict, location, distance ratio,
        baseline windows); ``records``: per fault record the shares of scored windows
        not Normal, Damage, with the right and with a wrong location, and the last message;
        ``other_healthy``: per other healthy record the shares of scored windows not
        Normal (false alarms) and with a location named; ``skipped``: files not read.

    """
    starts = np.array(f.healthy_starts)
    healthy = []
    for k in range(int(math.floor(starts[-1])) + 1):
        base = _healthy_baseline(f, lambda s, k=k: s + 1.0 <= k or s >= k + 1.0, config)
        i = int(np.argmin(np.abs(starts - k)))
        v = VerdictEngine(config, baseline=base).update(f.healthy[i], starts[i] + 1.0, 1.0,
                                                        f.healthy_rpm)
        healthy.append({'second': k, 'raw': v.raw, 'location': v.location,
                        'ratio': math.sqrt(v.novelty / v.threshold),
                        'n_independent': v.n_independent})
    base = _healthy_baseline(f, lambda s: True, config)
    records, others, skipped = {}, {}, list(f.skipped)
    for name, w in f.records.items():
        if len(w.rows) < config.raise_windows:
            skipped.append((name, f'{len(w.rows)} windows of 1 s; scoring starts at window '
                                  f'{config.raise_windows} (the debounce)'))
            continue
        eng = VerdictEngine(config, baseline=base)
        vs = [eng.update(r, j + 1.0, 1.0, w.rpm) for j, r in enumerate(w.rows)]
        scored = vs[config.raise_windows - 1:]
        if w.fault == 'none':
            others[name] = {
                'windows': len(scored),
                'not_normal': _share(scored, lambda v: v.verdict is not Verdict.NORMAL),
                'located': _share(scored, lambda v: v.location is not None),
                'last_message': describe(vs[-1])[:128]}
            continue
        want = EXPECT[w.fault]
        wrong = [v.location for v in scored if v.location not in (None, want)]
        records[name] = {
            'fault': w.fault, 'size_in': w.size_in, 'windows': len(scored),
            'n_independent': vs[0].n_independent,
            'not_normal': _share(scored, lambda v: v.verdict is not Verdict.NORMAL),
            'damage': _share(scored, lambda v: v.verdict is Verdict.DAMAGE),
            'location_right': _share(scored, lambda v: v.location == want),
            'location_wrong': _share(scored, lambda v: v.location not in (None, want)),
            'wrong_named': sorted(set(wrong)),
            'position': w.position, 'nominal_speed': w.nominal_speed,
            'last_message': describe(vs[-1])[:128]}
    return {'healthy': healthy, 'records': records, 'other_healthy': others,
            'skipped': skipped}


def _share(vs, pred):
    return float(np.mean([bool(pred(v)) for v in vs])) if vs else float('nan')


def rms_reference(t, rms, baseline_s=FEMTO_BASELINE_S, factor=REFERENCE_FACTOR,
                  run=REFERENCE_RUN, burst_s=0.1):
    """
    Return when the reference alarm is raised (None: never).

    It is raised at the ``run``-th burst in a row with RMS over ``factor`` x its baseline
    mean (the bursts that end within ``baseline_s``).
    """
    t, rms = np.asarray(t, float), np.asarray(rms, float)
    over = rms > factor * rms[t + burst_s <= baseline_s].mean()
    for i in range(run - 1, len(t)):
        if over[i - run + 1:i + 1].all():
            return float(t[i])
    return None


def score_pronostia(features, config=FEMTO_CONFIG):
    """
    Per-run first Warning, first Damage, reference alarm and what RMS did.

    ``rms_z_at_warning`` is the robust z of log RMS (against the 30-min baseline median
    and 1.4826 MAD) over the 10 bursts from the first Warning on (median), and
    ``rms_up_after_warning`` the share of bursts from the first Warning to the end with
    that z >= 3: a Warning on a transient is followed by a return, one on a lasting rise
    is not.
    """
    out = {}
    for name, f in features.items():
        eng = VerdictEngine(config)
        vs = [eng.update(r, ti + f.burst_s, f.burst_s, f.rpm) for ti, r in zip(f.t, f.rows)]
        t = np.array(f.t)
        life = float(t[-1])
        rms = np.array([r['rms'] for r in f.rows])
        kurt = np.array([r['kurtosis'] for r in f.rows])
        base = t + f.burst_s <= FEMTO_BASELINE_S
        lr = np.log(rms)
        med = float(np.median(lr[base]))
        spread = 1.4826 * float(np.median(np.abs(lr[base] - med)))
        z = (lr - med) / spread

        def first(kinds):
            return next((i for i, v in enumerate(vs) if v.verdict in kinds), None)

        iw = first((Verdict.WARNING, Verdict.DAMAGE))
        idm = first((Verdict.DAMAGE,))
        shifts = [i for i, v in enumerate(vs) if v.verdict is Verdict.BASELINE_SHIFT]
        out[name] = {
            'life_s': life,
            'first_warning_s': None if iw is None else float(t[iw]),
            'first_damage_s': None if idm is None else float(t[idm]),
            'reference_s': rms_reference(t, rms, burst_s=f.burst_s),
            'last': vs[-1].verdict,
            'n_independent': next((v.n_independent for v in vs
                                   if v.verdict is not Verdict.LEARNING), None),
            'baseline_shift_windows': len(shifts),
            'first_shift_s': float(t[shifts[0]]) if shifts else None,
            'shift_levels': sorted({vs[i].level.name for i in shifts}),
            'returns_to_normal': vs[-1].returns_to_normal,
            'zone_max': max((int(r['iso_zone']) for r in f.rows
                             if math.isfinite(r.get('iso_zone', float('nan')))), default=None),
            'rms_z_at_warning': None if iw is None else float(np.median(z[iw:iw + 10])),
            'rms_ratio_at_warning': None if iw is None else float(
                np.exp(np.median(lr[iw:iw + 10]) - med)),
            'rms_up_after_warning': None if iw is None else float(np.mean(z[iw:] >= 3)),
            'kurtosis_baseline': float(np.median(kurt[base])),
            'kurtosis_at_warning': None if iw is None else float(np.median(kurt[iw:iw + 10])),
            'first_warning_message': None if iw is None else describe(vs[iw])[:128],
            'last_message': describe(vs[-1])[:128]}
    return out


def _pct(v):
    return '–' if v is None or not math.isfinite(v) else f'{100 * v:.0f} %'


def _s(v):
    return '–' if v is None else f'{v:.0f} s'


def markdown(cwru, pronostia, cwru_sensor='drive_end', femto_axis='horizontal'):
    """Return the generated tables (Markdown); the sensors name what was scored."""
    sensor = '' if cwru_sensor == 'drive_end' else f', {cwru_sensor.replace("_", "-")} sensor'
    lines = ['# Scores of the two-sided verdict on real bearings', '',
             'Generated by `ros2 run bearing_studies score_monitor` '
             '(`bearing_studies/monitor_scores.py`); do not edit. Protocol and discussion: '
             '`docs/bearing_health.md`, "The two-sided verdict on real bearings".', '']
    if cwru is not None:
        h = cwru['healthy']
        lines += [f'## CWRU, healthy windows left out{sensor}', '',
                  '| second | raw verdict | location | distance / limit | baseline windows |',
                  '|---|---|---|---|---|']
        lines += [f'| {r["second"]} | {r["raw"].value} | {r["location"] or "–"} | '
                  f'{r["ratio"]:.2f} | {r["n_independent"]} |' for r in h]
        lines += ['', f'## CWRU, fault records (scored after the debounce){sensor}', '',
                  '| record | fault | windows | not Normal | Damage | location right | '
                  'location wrong (named) |', '|---|---|---|---|---|---|---|']
        for name, r in cwru['records'].items():
            named = f' ({", ".join(r["wrong_named"])})' if r['wrong_named'] else ''
            at = f' @{r["position"]}' if r['position'] else ''
            speed = ' (nominal speed)' if r['nominal_speed'] else ''
            lines.append(f'| {name} | {r["fault"]} {r["size_in"]:.3f}{at}{speed} | '
                         f'{r["windows"]} | {_pct(r["not_normal"])} | {_pct(r["damage"])} | '
                         f'{_pct(r["location_right"])} | {_pct(r["location_wrong"])}{named} |')
        lines += ['', 'Last message of each record:', '']
        lines += [f'* {name}: `{r["last_message"]}`' for name, r in cwru['records'].items()]
        lines.append('')
        if cwru['other_healthy']:
            lines += ['## CWRU, other healthy records (every window not Normal is a false '
                      f'alarm){sensor}', '', '| record | windows | not Normal | location named | '
                      'last message |', '|---|---|---|---|---|']
            lines += [f'| {name} | {r["windows"]} | {_pct(r["not_normal"])} | '
                      f'{_pct(r["located"])} | `{r["last_message"]}` |'
                      for name, r in cwru['other_healthy'].items()]
            lines.append('')
        if cwru['skipped']:
            lines += ['Files not scored:', '']
            lines += [f'* {name}: {why}' for name, why in cwru['skipped']]
            lines.append('')
    if pronostia is not None:
        lines += [f'## PRONOSTIA, {femto_axis} axis, one engine per run', '',
                  '| run | life | first Warning (share of life) | first Damage | reference | '
                  'lead: verdict / reference | RMS at first Warning (× baseline, z) | '
                  'bursts after it with RMS z ≥ 3 | kurtosis baseline / at Warning | '
                  'baseline_shift windows | returns to Normal | max ISO zone |',
                  '|---|---|---|---|---|---|---|---|---|---|---|---|']
        for name, r in pronostia.items():
            life, w, d, ref = (r['life_s'], r['first_warning_s'], r['first_damage_s'],
                               r['reference_s'])
            share = f' ({100 * w / life:.0f} %)' if w is not None else ''
            lead = '–'
            if w is not None:
                lead = (f'{(life - w) / 60:.0f} / '
                        f'{"–" if ref is None else f"{(life - ref) / 60:.0f}"} min')
            at = '–' if w is None else (f'{r["rms_ratio_at_warning"]:.2f}, '
                                        f'{r["rms_z_at_warning"]:.1f}')
            kw = '–' if w is None else f'{r["kurtosis_at_warning"]:.1f}'
            shift = str(r['baseline_shift_windows'])
            if r['first_shift_s'] is not None:
                shift += f' (from {r["first_shift_s"]:.0f} s, {"/".join(r["shift_levels"])})'
            lines.append(f'| {name} | {life / 3600:.2f} h | {_s(w)}{share} | {_s(d)} | '
                         f'{_s(ref)} | {lead} | {at} | {_pct(r["rms_up_after_warning"])} | '
                         f'{r["kurtosis_baseline"]:.1f} / {kw} | {shift} | '
                         f'{r["returns_to_normal"]} | {ZONES.get(r["zone_max"], "–")} |')
        lines += ['', 'First Warning message of each run:', '']
        lines += [f'* {name}: `{r["first_warning_message"]}`' for name, r in pronostia.items()]
        lines.append('')
    return '\n'.join(lines)


def default_datasets():
    """``$BEARING_DATASETS`` or ``../shared/datasets`` of the current directory."""
    import os
    return Path(os.environ.get('BEARING_DATASETS', Path.cwd().parent / 'shared' / 'datasets'))


def main(argv=None):
    """Score both data sets and write the generated tables (the console script)."""
    p = argparse.ArgumentParser(
        prog='score_monitor',
        description='Score the two-sided verdict on the CWRU and PRONOSTIA recordings and '
                    'write the generated tables (docs/generated/monitor_scores.md).')
    p.add_argument('--datasets', type=Path, default=None,
                   help='folder holding cwru/ and femto/ (default: $BEARING_DATASETS or '
                        '../shared/datasets)')
    p.add_argument('--out', type=Path, default=None,
                   help=f'Markdown file to write (default: {GENERATED}, or {GENERATED_OTHER} '
                        'when another sensor is scored)')
    p.add_argument('--only', choices=('cwru', 'pronostia'), default=None,
                   help='score one data set only')
    p.add_argument('--healthy', default=CWRU_HEALTHY,
                   help=f'CWRU record the baseline is learned from (default: {CWRU_HEALTHY}); '
                        'the other healthy records are judged against it')
    p.add_argument('--cwru-sensor', choices=CWRU_SENSORS, default='drive_end',
                   help='CWRU accelerometer scored (default: drive_end; fan_end sees the '
                        'drive-end faults from the other end of the motor)')
    p.add_argument('--femto-axis', choices=FEMTO_AXES, default='horizontal',
                   help='PRONOSTIA accelerometer scored (default: horizontal)')
    a = p.parse_args(argv)
    root = a.datasets or default_datasets()
    if not root.is_dir():
        p.error(f'no datasets folder at {root} (pass --datasets or set BEARING_DATASETS)')
    want = [k for k in ('cwru', 'pronostia') if a.only in (None, k)]
    have = {'cwru': (root / 'cwru').is_dir(), 'pronostia': (root / 'femto').is_dir()}
    if not any(have[k] for k in want):
        p.error(f'{root} holds neither cwru/ nor femto/')
    cwru = pron = None
    try:
        if 'cwru' in want and have['cwru']:
            print('CWRU: computing features ...', flush=True)
            cwru = score_cwru(cwru_features(root, a.healthy, a.cwru_sensor))
        if 'pronostia' in want and have['pronostia']:
            print('PRONOSTIA: computing features ...', flush=True)
            pron = score_pronostia(femto_features(root, axis=a.femto_axis))
    except (FileNotFoundError, ValueError) as e:
        p.error(str(e))
    text = markdown(cwru, pron, a.cwru_sensor, a.femto_axis)
    other = (a.cwru_sensor, a.femto_axis) != (CWRU_SENSORS[0], FEMTO_AXES[0])
    out = a.out or (GENERATED_OTHER if other else GENERATED)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text, encoding='utf-8')
    print(text)
    print(f'wrote {out}', file=sys.stderr)
    return 0


if __name__ == '__main__':
    sys.exit(main())
