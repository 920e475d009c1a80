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

"""The default health mode's reports: verdict, words, values, remaining life and state file."""

import json

from bearing_health.baseline_monitor import BaselineMonitor, MonitorConfig, RUL_LEARNING
from bearing_health.condition_baseline import BaselineConfig
from bearing_health.degradation import NO_DEGRADATION, packaged_prior_path, PrognosisPrior
from bearing_health.engine import EngineConfig, HealthEngine
from bearing_health.health_model import config_path, DEFAULT_MODEL, HealthModel
from bearing_health.rules import ThresholdConfig
from bearing_health.state import _checksum, SCHEMA, state_path
from bearing_health.verdict_engine import VerdictEngineConfig
from bearing_msgs_py.health import Level, verdict_problem, VERDICT_WORDS
import numpy as np
import pytest

LEARN_S = 100.0


def _window(rng, t, scale=1.0, line_db=3.0, speed=1500.0, status=0.0, window_s=1.0):
    """
    Return an index vector of the feature node's schema.

    ``scale`` > 1 is a growing outer fault.
    """
    rms = 0.8 * scale * np.exp(rng.normal(0, 0.03))
    kurt = 3.0 * scale ** 0.5 * np.exp(rng.normal(0, 0.03))
    return {'window_end_s': t, 'window_s': window_s, 'speed_rpm': speed, 'status': status,
            'rms': rms, 'kurtosis': kurt, 'peak': 4 * rms, 'macw': 0.7 * scale,
            'nie': 0.6 * scale, 'cd': 8.2 / scale, 'velocity_rms': 1.2 * scale,
            'iso_zone': 1.0 if scale < 2 else 2.0,
            'line_db_bpfo': line_db + rng.normal(0, 0.5), 'line_harmonics_bpfo': 0.0,
            'line_db_bpfi': 3.0 + rng.normal(0, 0.5), 'line_harmonics_bpfi': 0.0,
            'line_db_bsf2': 3.0 + rng.normal(0, 0.5), 'line_harmonics_bsf2': 0.0,
            'fault_location': 2.0}


def _monitor(state_dir=None, prior=True, bearing_id='b1'):
    cfg = MonitorConfig(bearing_id=bearing_id, verdict=VerdictEngineConfig(
        baseline=BaselineConfig(learn_s=LEARN_S, min_windows=10)), state_dir=state_dir)
    return BaselineMonitor(cfg, PrognosisPrior.load(packaged_prior_path()) if prior else None)


def _stream(rng, n_healthy=150, n_fault=40, n_back=30):
    """Healthy, an outer-race fault with its BPFO line, a recovery; bad windows between."""
    t = 0.0
    for i in range(n_healthy + n_fault + n_back):
        t += 1.0
        fault = n_healthy <= i < n_healthy + n_fault
        if i % 37 == 5:
            yield _window(rng, t, status=2.0)          # a flatline window
            continue
        yield (_window(rng, t, scale=3.0, line_db=25.0) if fault else _window(rng, t))


def _harmonics(w):
    """Add the harmonics that come with a strong BPFO line."""
    if w['line_db_bpfo'] > 15:
        w['line_harmonics_bpfo'] = 4.0
    return w


def _engines():
    model = HealthModel.load(config_path(DEFAULT_MODEL))
    yield 'baseline', _monitor()
    for mode in ('absolute', 'relative'):
        yield mode, HealthEngine(EngineConfig(thresholds=ThresholdConfig(mode=mode),
                                              baseline_s=LEARN_S), model)


@pytest.mark.parametrize('mode', ['baseline', 'absolute', 'relative'])
def test_level_first_word_and_verdict_agree_on_every_status(mode):
    rng = np.random.default_rng(5)
    eng = dict(_engines())[mode]
    seen = set()
    for i, w in enumerate(_stream(rng)):
        rep = eng.update(_harmonics(w)).report
        if i % 50 == 49:
            rep_stale = eng.stale(40.0).report
            assert verdict_problem(rep_stale.level, rep_stale.message,
                                   rep_stale.values['verdict']) is None
            seen.add(rep_stale.values['verdict'])
        v = rep.values['verdict']
        assert verdict_problem(rep.level, rep.message, v) is None, (i, rep.level, rep.message)
        assert rep.message.split(':')[0] == VERDICT_WORDS[v], rep.message
        seen.add(v)
    # the stream made the monitor say more than one thing
    assert {'sensor_fault', 'stale'} <= seen and len(seen & {'normal', 'learning'}) >= 1
    assert seen & {'warning', 'damage'}, seen


def test_a_level_held_while_learning_says_its_own_word():
    """Relative thesis mode, a Damage grade during learning, then normal windows."""
    model = HealthModel.load(config_path(DEFAULT_MODEL))
    eng = HealthEngine(EngineConfig(thresholds=ThresholdConfig(mode='relative'),
                                    baseline_s=1800.0, debounce_windows=3), model)
    reps = []
    for i in range(12):
        big = 3 <= i < 8    # Table 7.1 test 1 end values: the grade says damage
        nie, cd, macw = (2.3, 5.3, 2.5) if big else (0.6, 8.2, 0.7)
        reps.append(eng.update({'nie': nie, 'cd': cd, 'macw': macw, 'window_end_s': float(i),
                                'status': 0.0, 'speed_rpm': 1797.0, 'window_s': 1.0}).report)
    for r in reps:
        assert verdict_problem(r.level, r.message, r.values['verdict']) is None, r.message
        if r.level != Level.OK:
            assert not r.message.startswith(('Normal', 'Learning')), r.message


def test_learning_then_normal_words_and_no_remaining_life_while_learning():
    rng = np.random.default_rng(6)
    mon = _monitor()
    first = mon.update(_window(rng, 1.0)).report
    assert first.values['verdict'] == 'learning' and first.level == Level.OK
    assert first.message.startswith('Learning: baseline at 1500 rpm;'), first.message
    assert 'windows' in first.message and 'to go' in first.message
    assert int(first.values['baseline_windows_missing']) == 9
    assert float(first.values['baseline_seconds_missing']) > 0
    assert first.values['rul'] == RUL_LEARNING and first.values['rul_s'] == 'n/a'
    assert first.values['velocity_rms'] == '1.2' and first.values['iso_zone'] == 'A'
    reps = [mon.update(_window(rng, float(t))).report for t in range(2, 130)]
    done = [r for r in reps if r.values['verdict'] != 'learning']
    assert done and done[0].values['verdict'] == 'normal', done[0].message
    assert done[0].values['rul'] == NO_DEGRADATION
    assert all(r.values['rul'] == RUL_LEARNING for r in reps if r.values['verdict'] == 'learning')
    assert len(done[0].message) <= 128 and 'novelty' in done[0].message


def test_an_unseen_speed_learns_its_own_baseline():
    rng = np.random.default_rng(7)
    mon = _monitor()
    for t in range(1, 130):
        mon.update(_window(rng, float(t)))
    rep = mon.update(_window(rng, 131.0, speed=1800.0)).report
    assert rep.values['verdict'] == 'baseline_shift' and rep.level == Level.OK
    assert 'learning its own baseline' in rep.message[:100], rep.message


def test_relearn_forgets_the_current_speed_or_every_speed_and_writes_the_state(tmp_path):
    rng = np.random.default_rng(9)
    mon = _monitor(state_dir=str(tmp_path))
    for t in range(1, 130):
        mon.update(_window(rng, float(t)))
    for t in range(130, 260):
        mon.update(_window(rng, float(t), speed=1800.0))
    assert mon.update(_window(rng, 261.0)).report.values['verdict'] == 'normal'
    assert mon.relearn() == 'forgot the baseline of 1500 rpm; learning from the next window'
    # written at once: a monitor started from the file learns 1500 rpm again, not 1800 rpm
    back = _monitor(state_dir=str(tmp_path))
    rep = back.update(_window(rng, 262.0)).report
    assert rep.values['verdict'] == 'baseline_shift', rep.message
    assert 'learning its own baseline' in rep.message
    assert back.update(_window(rng, 263.0, speed=1800.0)).report.values['verdict'] == 'normal'
    assert back.relearn(all_speeds=True) == ('forgot the baseline of every speed; learning '
                                             'from the next window')
    rep = back.update(_window(rng, 264.0, speed=1800.0)).report
    assert rep.values['verdict'] == 'learning' and rep.values['rul'] == RUL_LEARNING
    assert back.rul is not None and back.rul.to_dict() != mon.rul.to_dict()
    assert _monitor().relearn() == ('nothing learned yet at every speed; learning from the '
                                    'next window')


def test_a_located_fault_leads_the_message_and_the_return_to_normal_is_counted():
    rng = np.random.default_rng(8)
    mon = _monitor()
    for t in range(1, 130):
        mon.update(_window(rng, float(t)))
    fault = [mon.update(_harmonics(_window(rng, 130.0 + i, scale=1.3, line_db=20.0))).report
             for i in range(6)]
    alarm = [r for r in fault if r.level in (Level.WARN, Level.ERROR)]
    assert alarm, [r.message for r in fault]
    assert alarm[-1].values['suspected_location'] == 'outer race'
    head = alarm[-1].message[:100]
    assert head.startswith(('Warning: outer race: BPFO line',
                            'Damage: outer race: BPFO line')), head
    assert 'location_held_windows' not in alarm[-1].values
    # the line dips in one window: the location stays, and the values say for how long
    dip = mon.update(_window(rng, 136.0, scale=1.3, line_db=3.0)).report
    assert dip.level in (Level.WARN, Level.ERROR), dip.message
    assert dip.values['suspected_location'] == 'outer race'
    assert dip.values['location_held_windows'] == '1'
    assert ': outer race: line last seen 1 window ago; ' in dip.message
    back = [mon.update(_window(rng, 140.0 + i)).report for i in range(10)]
    assert back[-1].values['verdict'] == 'normal', [r.message for r in back]
    assert back[-1].values['returns_to_normal'] == '1'


def test_state_resumes_and_an_old_schema_file_starts_a_new_baseline(tmp_path):
    rng = np.random.default_rng(9)
    mon = _monitor(str(tmp_path))
    for t in range(1, 130):
        mon.update(_window(rng, float(t)))
    again = _monitor(str(tmp_path))
    assert again.state_problem is None and again.state_note is None
    rep = again.update(_window(rng, 131.0)).report
    assert rep.values['verdict'] == 'normal', rep.message
    # another identity never loads it
    other = _monitor(str(tmp_path), bearing_id='b2')
    assert other.update(_window(rng, 1.0)).report.values['verdict'] == 'learning'

    # a state file of the schema the thesis engine wrote before (version 1, no mode)
    old = HealthEngine(EngineConfig(bearing_id='b3', state_dir=str(tmp_path),
                                    thresholds=ThresholdConfig(mode='relative'), baseline_s=5.0))
    for t in range(10):
        old.update({'nie': 0.6, 'cd': 8.2, 'macw': 0.7, 'window_end_s': float(t), 'status': 0.0})
    path = state_path(tmp_path, 'b3')
    doc = json.loads(path.read_text())
    payload = {k: v for k, v in doc['payload'].items() if k != 'mode'}
    doc.update(schema_version=1, payload=payload, checksum_sha256=_checksum(payload))
    assert doc['schema'] == SCHEMA
    path.write_text(json.dumps(doc))
    fresh = _monitor(str(tmp_path), bearing_id='b3')
    assert fresh.state_problem is None and 'learning a new baseline' in fresh.state_note
    rep = fresh.update(_window(rng, 1.0)).report
    assert rep.values['verdict'] == 'learning'
    assert 'another health mode' in rep.values['state_file_note']
    assert list(tmp_path.glob('b3.health_state.json.rejected-*'))   # kept for inspection
    # the thesis engine still resumes a version-1 file of its own
    path2 = state_path(tmp_path, 'b4')
    doc['bearing_id'] = 'b4'
    path2.write_text(json.dumps(doc))
    eng = HealthEngine(EngineConfig(bearing_id='b4', state_dir=str(tmp_path),
                                    thresholds=ThresholdConfig(mode='relative'), baseline_s=5.0))
    assert eng.state_problem is None and eng.baseline.done


def test_a_garbled_state_payload_never_crashes(tmp_path):
    rng = np.random.default_rng(10)
    mon = _monitor(str(tmp_path))
    mon.update(_window(rng, 1.0))
    path = state_path(tmp_path, 'b1')
    doc = json.loads(path.read_text())
    payload = {'mode': 'baseline', 'verdict': {'baseline': 'garbage'}}
    doc.update(payload=payload, checksum_sha256=_checksum(payload))
    path.write_text(json.dumps(doc))
    again = _monitor(str(tmp_path))
    assert 'content invalid' in again.state_problem
    assert again.update(_window(rng, 2.0)).report.values['verdict'] == 'learning'
