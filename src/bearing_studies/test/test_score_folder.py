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
score_monitor on a folder of CWRU files it has never seen, named as the datasets README does.

The files are written here (Gaussian noise in the Data Center's variable layout): the
scoring must take every drive-end record in the folder, judge the other healthy records
against the baseline, read a record without a speed at its load's nominal speed and say
so, and list what it could not read instead of stopping or guessing.
"""

from bearing_studies import monitor_scores as ms
import numpy as np
import pytest
from scipy.io import savemat


def _write(folder, name, record, fs, seconds, sigma, seed, rpm=1797.0, fan_end=True):
    x = np.random.default_rng(seed).normal(0.0, sigma, (int(fs * seconds), 1))
    data = {f'X{record:03d}_DE_time': x}
    if fan_end:
        data[f'X{record:03d}_FE_time'] = x
    if rpm is not None:
        data[f'X{record:03d}RPM'] = np.array([[rpm]])
    savemat(folder / name, data)


@pytest.fixture(scope='module')
def folder(tmp_path_factory):
    root = tmp_path_factory.mktemp('datasets')
    cwru = root / 'cwru'
    cwru.mkdir()
    _write(cwru, 'normal_0_97.mat', 97, 48000.0, 5.1, 0.1, 0)
    _write(cwru, 'normal_1_98.mat', 98, 48000.0, 4.0, 0.1, 1, rpm=1772.0)
    # Six times the healthy RMS (white at 12 kHz against white at 48 kHz decimated by 4).
    _write(cwru, '12k_Drive_End_IR028_0_3001.mat', 3001, 12000.0, 4.0, 0.3, 2, rpm=None)
    _write(cwru, '12k_Fan_End_B007_0_282.mat', 282, 12000.0, 1.0, 0.1, 3)
    _write(cwru, '12k_Drive_End_OR007@12_0_144.mat', 144, 12000.0, 0.5, 0.1, 4)
    savemat(cwru / 'notes.mat', {'x': np.zeros(3)})
    return root


def test_every_record_in_the_folder_is_read_and_the_rest_is_listed_with_why(folder):
    base, records, skipped = ms.read_cwru_folder(folder)
    assert (base.name, base.fs) == ('normal_0_97', 48000.0)
    assert [(n, r.fault, r.speed_rpm, r.speed_nominal, x.size) for n, r, x in records] == [
        ('IR028_0_3001', 'inner', 1797.0, True, 48000),
        ('OR007@12_0_144', 'outer', 1797.0, False, 6000),
        ('normal_1_98', 'none', 1772.0, False, 48000)]
    why = dict(skipped)
    assert set(why) == {'12k_Fan_End_B007_0_282.mat', 'notes.mat'}
    assert 'fan-end SKF 6203' in why['12k_Fan_End_B007_0_282.mat']
    assert 'not a CWRU record name' in why['notes.mat']
    with pytest.raises(FileNotFoundError, match='no healthy record normal_3_100.mat'):
        ms.read_cwru_folder(folder, healthy='normal_3_100')


def test_other_healthy_records_are_judged_as_healthy_and_faults_as_faults(folder):
    s = ms.score_cwru(ms.cwru_features(folder))
    assert list(s['other_healthy']) == ['normal_1_98']
    assert s['other_healthy']['normal_1_98']['not_normal'] == 0.0
    assert s['records']['IR028_0_3001']['not_normal'] == 1.0
    assert s['records']['IR028_0_3001']['nominal_speed']
    text = ms.markdown(s, None)
    assert '| IR028_0_3001 | inner 0.028 (nominal speed) |' in text
    assert '| normal_1_98 | 3 | 0 % |' in text
    assert '* notes.mat: notes.mat: not a CWRU record name' in text
    # a record shorter than the debounce is listed, not scored
    assert 'OR007@12_0_144' not in s['records']
    assert '* OR007@12_0_144: 0 windows of 1 s; scoring starts at window 2' in text


def test_the_other_sensor_is_scored_and_a_file_without_it_is_listed(folder, tmp_path):
    _write(folder / 'cwru', '12k_Drive_End_IR007_2_107.mat', 107, 12000.0, 3.0, 0.3, 5,
           fan_end=False)
    try:
        _, records, skipped = ms.read_cwru_folder(folder, sensor='fan_end')
        names = [n for n, _, _ in records]
        assert 'IR028_0_3001' in names and 'IR007_2_107' not in names
        assert dict(skipped)['12k_Drive_End_IR007_2_107.mat'] == 'no fan_end signal in the file'
        out = tmp_path / 'other.md'
        assert ms.main(['--datasets', str(folder), '--only', 'cwru', '--cwru-sensor', 'fan_end',
                        '--out', str(out)]) == 0
        assert '## CWRU, fault records (scored after the debounce), fan-end sensor' in \
            out.read_text()
    finally:
        (folder / 'cwru' / '12k_Drive_End_IR007_2_107.mat').unlink()
    with pytest.raises(ValueError, match='sensor must be one of'):
        ms.read_cwru_folder(folder, sensor='base')


def test_score_monitor_refuses_a_folder_without_data_clearly(tmp_path, capsys):
    with pytest.raises(SystemExit) as e:
        ms.main(['--datasets', str(tmp_path), '--out', str(tmp_path / 'x.md')])
    assert e.value.code == 2
    assert 'holds neither cwru/ nor femto/' in capsys.readouterr().err
    (tmp_path / 'cwru').mkdir()
    with pytest.raises(SystemExit):
        ms.main(['--datasets', str(tmp_path), '--out', str(tmp_path / 'x.md'), '--only',
                 'cwru'])
    assert 'no healthy record normal_0_97.mat' in capsys.readouterr().err


def test_a_run_shorter_than_its_learning_period_is_scored_as_learning_throughout(tmp_path):
    femto = tmp_path / 'femto'
    femto.mkdir()
    rng = np.random.default_rng(6)
    np.savez(femto / 'Bearing3_9.npz', acc=rng.normal(0, 0.3, (12, 2560, 2)).astype(np.float32),
             clock_s=np.arange(12) * 10.0, snapshot_index=np.arange(1, 13), fs_hz=25600.0,
             snapshot_period_s=10.0, channels=np.array(['horizontal', 'vertical']))
    r = ms.score_pronostia(ms.femto_features(tmp_path))['Bearing3_9']
    assert (r['life_s'], r['first_warning_s'], r['n_independent']) == (110.0, None, None)
    assert r['last'] is ms.Verdict.LEARNING
    assert '| Bearing3_9 | 0.03 h | – |' in ms.markdown(None, {'Bearing3_9': r})
    v = ms.femto_features(tmp_path, axis='vertical')['Bearing3_9']
    acc = np.load(femto / 'Bearing3_9.npz')['acc'][:, :, 1].astype(float) * 9.80665
    assert [r['rms'] for r in v.rows] == pytest.approx(np.sqrt((acc ** 2).mean(axis=1)))
    assert '## PRONOSTIA, vertical axis' in ms.markdown(None, {}, femto_axis='vertical')


def test_a_run_without_the_asked_axis_is_refused_by_name(tmp_path):
    femto = tmp_path / 'femto'
    femto.mkdir()
    np.savez(femto / 'Bearing1_9.npz', acc=np.ones((3, 2560, 1), np.float32),
             clock_s=np.arange(3) * 10.0, snapshot_index=np.arange(1, 4), fs_hz=25600.0,
             snapshot_period_s=10.0, channels=np.array(['horizontal']))
    with pytest.raises(ValueError, match='Bearing1_9: no vertical channel'):
        ms.femto_features(tmp_path, axis='vertical')
