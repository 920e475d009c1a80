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
The two-sided verdict on real bearings (CWRU, PRONOSTIA): the goals, measured.

The scoring is ``bearing_studies.monitor_scores`` (``ros2 run bearing_studies
score_monitor``), protocol in its docstring and in docs/bearing_health.md ("The two-sided
verdict on real bearings"): every constant is the module default chosen a priori, nothing
is fitted to these records. One assertion per goal and record; a goal not reached is a
strict xfail whose reason gives the measured number. The records are those of the data
folder (``$BEARING_DATASETS``, default ``../shared/datasets``), so pointed at another copy
of the public data sets the same goals are asserted on its records.

Each goal is also asserted on the other accelerometer of the same recordings (CWRU fan
end, PRONOSTIA vertical axis): channels no rule or constant was chosen on, the nearest
thing here to recordings the monitor has never seen. A sensor at the other end of the
motor is not where a plant would mount it for the drive-end bearing, so the shortfalls
there say how far the rules carry, not what the product promises.
"""

from bearing_health.verdict import Verdict
from bearing_sim.real_data import cwru_files, cwru_name, femto_runs
from bearing_studies import monitor_scores as ms
from conftest import datasets_root
import pytest

pytestmark = pytest.mark.slow

DATASETS = datasets_root()
needs_data = pytest.mark.skipif(not (DATASETS / 'cwru').is_dir(),
                                reason=f'real data not found at {DATASETS} '
                                       '(set BEARING_DATASETS to the shared datasets folder)')


def _records():
    out = {}
    for path in cwru_files(DATASETS):
        try:
            info = cwru_name(path)
        except ValueError:
            continue                    # not a drive-end record: score_monitor lists it
        if path.stem != ms.CWRU_HEALTHY:
            out[ms.record_name(path)] = info
    return out


RECORDS = _records()
RACES = [n for n, i in RECORDS.items() if i.fault in ('inner', 'outer')]
BALLS = [n for n, i in RECORDS.items() if i.fault == 'ball']
FAULTS = RACES + BALLS
LARGE = [n for n in FAULTS if RECORDS[n].size_in >= 0.021]
HEALTHY = [n for n, i in RECORDS.items() if i.fault == 'none']
RUNS = femto_runs(DATASETS)

# Goals not reached, with the number measured by score_monitor (2026-12-25,
# docs/generated/monitor_scores.md and monitor_scores_other_sensors.md). Keyed by goal,
# record and sensor. Strict: a goal that starts to pass must leave.
SHORT = {
    ('locate', 'IR007_1_106', 'drive_end'): 'inner race named in 89 % of windows (8 of 9, 1 '
                                            'of them held; goal 95 %)',
    ('damage', 'B021_0_222', 'drive_end'): 'Damage in 56 % of windows (goal 80 %)',
    ('damage', 'B021_1_223', 'drive_end'): 'Damage in 33 % of windows (goal 80 %)',
    # Not a false alarm by the data: RMS 1.4 x its 30-min level at the first Warning and
    # above 3 of its spreads in every later burst, rising steadily to Damage at 3400 s.
    ('half', 'Bearing2_2', 'horizontal'): 'first Warning at 2480 s of a 7960 s life (31 %) '
                                          'on a lasting RMS rise',
    # The other sensors (docs/bearing_health.md, "Other sensors of the same recordings").
    ('locate', 'IR007_1_106', 'fan_end'): 'inner race named in 33 % of windows',
    ('damage', 'B021_0_222', 'fan_end'): 'Damage in 0 % of windows',
    ('damage', 'B021_1_223', 'fan_end'): 'Damage in 0 % of windows',
    ('ball', 'B007_1_119', 'fan_end'): 'reported in 0 % of windows',
    ('ball', 'B021_0_222', 'fan_end'): 'reported in 0 % of windows',
    ('ball', 'B021_1_223', 'fan_end'): 'reported in 0 % of windows',
    ('half', 'Bearing1_1', 'vertical'): 'first Warning at 5160 s (18 %): RMS down, MACW up '
                                        'after a spiky run-in (baseline kurtosis 19.5)',
    ('half', 'Bearing2_2', 'vertical'): 'first Warning at 2000 s (25 %) on a lasting RMS rise',
    ('half', 'Bearing2_3', 'vertical'): 'first Warning at 2600 s (13 %) on bursts of 4.6 x '
                                        'the RMS (the RMS reference fires at 2680 s)',
    ('order', 'Bearing1_3', 'vertical'): 'Damage at 16520 s by ISO zone D in two bursts in a '
                                         'row (shocks of 6.5-64 mm/s), no Warning first',
}
SENSORS = {'cwru': ms.CWRU_SENSORS, 'femto': ms.FEMTO_AXES}


def _cases(goal, names, data='cwru'):
    out = []
    for sensor in SENSORS[data]:
        for n in names:
            reason = SHORT.get((goal, n, sensor))
            marks = pytest.mark.xfail(strict=True, reason=reason) if reason else ()
            out.append(pytest.param(sensor, n, id=f'{sensor}-{n}', marks=marks))
    return out


def _scores(score):
    cache = {}

    def get(sensor):
        if sensor not in cache:
            cache[sensor] = score(sensor)
        return cache[sensor]
    return get


@pytest.fixture(scope='module')
def cwru():
    return _scores(lambda s: ms.score_cwru(ms.cwru_features(DATASETS, sensor=s)))


@pytest.fixture(scope='module')
def femto():
    return _scores(lambda s: ms.score_pronostia(ms.femto_features(DATASETS, axis=s)))


@needs_data
@pytest.mark.parametrize('sensor', ms.CWRU_SENSORS)
def test_cwru_healthy_windows_left_out_raise_no_warning(cwru, sensor):
    h = cwru(sensor)['healthy']
    assert [r['raw'] for r in h] == [Verdict.NORMAL] * len(h)


@needs_data
@pytest.mark.parametrize('sensor', ms.CWRU_SENSORS)
def test_cwru_healthy_windows_left_out_name_no_location(cwru, sensor):
    h = cwru(sensor)['healthy']
    assert [r['location'] for r in h] == [None] * len(h)


@needs_data
@pytest.mark.parametrize('sensor,name', _cases('detect', RACES))
def test_cwru_race_faults_are_not_normal(cwru, sensor, name):
    assert cwru(sensor)['records'][name]['not_normal'] >= 0.95


@needs_data
@pytest.mark.parametrize('sensor,name', _cases('locate', RACES))
def test_cwru_race_fault_location_is_right(cwru, sensor, name):
    assert cwru(sensor)['records'][name]['location_right'] >= 0.95


@needs_data
@pytest.mark.parametrize('sensor,name', _cases('wrong', FAULTS))
def test_cwru_no_wrong_location_is_named(cwru, sensor, name):
    assert cwru(sensor)['records'][name]['location_wrong'] == 0.0


@needs_data
@pytest.mark.parametrize('sensor,name', _cases('healthy', HEALTHY))
def test_cwru_other_healthy_records_raise_no_warning_and_name_no_location(cwru, sensor, name):
    r = cwru(sensor)['other_healthy'][name]
    assert (r['not_normal'], r['located']) == (0.0, 0.0)


@needs_data
@pytest.mark.parametrize('sensor,name', _cases('damage', LARGE))
def test_cwru_large_faults_reach_damage(cwru, sensor, name):
    assert cwru(sensor)['records'][name]['damage'] >= 0.80


@needs_data
@pytest.mark.parametrize('sensor,name', _cases('ball', BALLS))
def test_cwru_ball_faults_are_reported(cwru, sensor, name):
    assert cwru(sensor)['records'][name]['not_normal'] >= 0.50


@needs_data
@pytest.mark.parametrize('sensor,name', _cases('half', RUNS, 'femto'))
def test_pronostia_no_warning_in_the_first_half_of_life(femto, sensor, name):
    r = femto(sensor)[name]
    assert r['first_warning_s'] is None or r['first_warning_s'] >= r['life_s'] / 2


@needs_data
@pytest.mark.parametrize('sensor,name', _cases('order', RUNS, 'femto'))
def test_pronostia_warning_comes_before_damage(femto, sensor, name):
    r = femto(sensor)[name]
    assert (r['first_warning_s'] is not None and r['first_damage_s'] is not None
            and r['first_warning_s'] < r['first_damage_s'])


@needs_data
@pytest.mark.parametrize('sensor,name', _cases('end', RUNS, 'femto'))
def test_pronostia_damage_by_the_end_of_life(femto, sensor, name):
    assert femto(sensor)[name]['last'] is Verdict.DAMAGE


@needs_data
@pytest.mark.parametrize('sensor,name', _cases('lead', RUNS, 'femto'))
def test_pronostia_first_warning_no_later_than_the_rms_reference(femto, sensor, name):
    r = femto(sensor)[name]
    assert r['first_warning_s'] is not None and (
        r['reference_s'] is None or r['first_warning_s'] <= r['reference_s'])
