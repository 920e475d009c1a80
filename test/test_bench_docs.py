"""bench/run_all.py writes docs/benchmarks.md: the hand-written text stays, the table changes."""

from pathlib import Path
import sys

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / 'bench'))

import run_all  # noqa: E402

MACHINE = {'nproc': 2, 'cpu_model': 'Some CPU', 'mem_total_mb': 24576, 'python': '3.11.7',
           'platform': 'Linux-6.18', 'time_utc': '2026-12-16T11:19:00Z',
           'load_avg_start': [0.43, 0.5, 0.6], 'load_avg_end': [18.0, 9.0, 4.0]}


def test_machine_note_is_dated_and_names_the_machine_and_the_load():
    note = run_all.machine_note(MACHINE, quick=False, wall_s=624.0)
    for part in ('2026-12-16', 'full run of 10.4 min', '2 cores (Some CPU)', '24 GB',
                 'Python 3.11.7', '0.43 / 0.50 / 0.60 at the start', '18.00 / 9.00 / 4.00 at the '
                                                                     'end'):
        assert part in note, (part, note)


def test_write_docs_keeps_the_hand_written_part_and_replaces_the_generated_one(tmp_path):
    doc = tmp_path / 'benchmarks.md'
    doc.write_text(
        f'# Benchmarks\n\nWhat each figure means.\n\n{run_all.DOCS_MARKER}\n\nold table\n')
    run_all.write_docs(doc, 'note one', '| a |\n|---|\n| 1 |')
    run_all.write_docs(doc, 'note two', '| a |\n|---|\n| 2 |')
    text = doc.read_text()
    assert text.startswith('# Benchmarks\n\nWhat each figure means.\n')
    assert text.count(run_all.DOCS_MARKER) == 1
    assert 'note two' in text and '| 2 |' in text
    assert 'old table' not in text and 'note one' not in text and '| 1 |' not in text


def test_the_repository_doc_has_the_marker():
    assert run_all.DOCS_MARKER in (ROOT / 'docs' / 'benchmarks.md').read_text()


# ------------------------------------------------------------------ rows of the scale parts
def _clock(carried, rate=24000.0, sets=1, runs=10):
    return {'args': {'rate': rate, 'sets': sets, 'runs': runs, 'duration': 60.0},
            'runs': [{'run': i, 'carried': i < carried,
                      'sim_lag_ms': 5.0 if i < carried else 900.0, 'intake_missing': 0,
                      'publish_rate_hz': rate if i < carried else 0.8 * rate,
                      'load_avg_start': [0.4 + i, 1, 1], 'load_avg_end': [1.0 + i, 1, 1]}
                     for i in range(runs)]}


def test_clock_rows_count_the_runs_carried_against_nine_of_ten():
    (row,) = run_all.clock_rows(_clock(7))
    assert row['measured'] == '7 of 10 runs (goal 9 of 10)' and row['met'] == '**no**'
    assert '1 bearing set(s) at 24 kHz' in row['figure'] and '10 × 60 s' in row['figure']
    assert '5, 5, 5, 5, 5, 5, 5, 900, 900, 900' in row['peer']
    assert 'lowest achieved 19.20 kHz' in row['peer'] and 'load 0.4–10.0' in row['peer']
    (row,) = run_all.clock_rows(_clock(9, rate=6000.0, sets=4))
    assert row['measured'] == '9 of 10 runs (goal 9 of 10)' and row['met'] == '**yes**'
    assert '4 bearing set(s) at 6 kHz' in row['figure']
    # one run (--quick) cannot show 9 of 10
    (row,) = run_all.clock_rows(_clock(1, runs=1))
    assert row['measured'] == '1 of 1 runs (goal 9 of 10)' and row['met'] == 'n/a'


def _block_run(n, carried, cpu):
    per = {k: {'median': v, 'min': v, 'max': v, 'n': n}
           for k, v in (('simulator', cpu / 2), ('features', cpu / 3), ('health', cpu / 6))}
    return {'n_sets': n, 'carried': carried, 'sets_carried': n if carried else n - 1,
            'cpu_cores_per_set': {'median': cpu, 'min': cpu, 'max': cpu, 'n': n},
            'cpu_cores_per_process': per, 'cpu_cores_total': n * cpu, 'rss_mb_total': n * 600.0,
            'windows_ok': 6 * n - (0 if carried else 2), 'windows': 6 * n, 'intake_missing': 0,
            'sim_lag_ms_max': 20.0, 'load_avg_start': [1.0, 1, 1], 'load_avg_end': [2.5, 1, 1]}


def test_block_rows_give_cpu_per_bearing_and_the_largest_number_carried():
    res = {'args': {'rate': 6000.0, 'block_size': 600, 'duration': 60.0},
           'runs': [_block_run(1, True, 0.04), _block_run(8, True, 0.06),
                    _block_run(16, False, 0.07)],
           'max_sets_carried': 8, 'stopped_by': '16 sets not carried: windows OK 94/96'}
    rows = run_all.block_rows(res)
    assert len(rows) == 4
    one, eight, _, last = rows
    assert one['measured'].startswith('0.040 [0.040–0.040] = 0.020 + 0.013 + 0.007')
    assert one['met'] == '**yes**' and eight['met'] == '**no**'
    assert one['goal'] == '≤ 0.05 core per bearing, carried'
    # cheap enough but not carried: not met
    res['runs'][2]['cpu_cores_per_set'] = {'median': 0.04, 'min': 0.04, 'max': 0.04}
    assert run_all.block_rows(res)[2]['met'] == '**no**'
    assert 'carried 8/8, windows OK 48/48' in eight['peer'] and 'RSS 4.7 GB' in eight['peer']
    assert 'load 1.0–2.5' in eight['peer']
    assert last['measured'] == '8 (tried 1, 8, 16)' and last['goal'] == '≥ 24'
    assert last['met'] == '**no**' and 'windows OK 94/96' in last['peer']
    res['max_sets_carried'] = 24
    assert run_all.block_rows(res)[-1]['met'] == '**yes**'
    assert 'one process per node per bearing' in last['figure']
    res['args']['per_process'] = True
    assert all('bearings per process' in r['figure'] for r in run_all.block_rows(res))


def test_a_reused_part_keeps_its_figures_and_says_when_it_ran(tmp_path):
    import json
    res = {'machine': {'time_utc': '2026-01-02T03:04:05Z', 'load_avg': [0.5, 0.4, 0.3]},
           'args': {'rate': 6000.0}}
    (tmp_path / 'clock4.json').write_text(json.dumps(res))
    info = run_all.reused_part('clock4', tmp_path)
    assert info['reused'] and info['result'] == res
    assert info['time_utc'] == '2026-01-02T03:04:05Z' and info['load_avg_start'] == [0.5, 0.4, 0.3]
    with pytest.raises(SystemExit, match='no earlier result'):
        run_all.reused_part('clock24', tmp_path)


def test_pronostia_row_says_lossless_or_why_not():
    run = {'published': 1536000, 'blocks': 600, 'received': 1536000, 'missing': 0,
           'windows_expected': 6, 'windows': 6, 'windows_ok': 6, 'stream_s': 60.1,
           'feature_cpu_cores': 0.3, 'publisher_late_ms_max': 4.2, 'lossless': True,
           'load_avg_start': [0.5, 1, 1], 'load_avg_end': [1.5, 1, 1]}
    res = {'sample_rate_hz': 25600.0, 'args': {'record': '/d/femto/Bearing1_1.npz'}, 'run': run}
    (row,) = run_all.pronostia_rows(res)
    assert 'blocks at 25.6 kHz, 2 axes (PRONOSTIA Bearing1_1' in row['figure']
    assert row['measured'] == '1536000 / 1536000 / 0' and row['met'] == '**yes**'
    assert 'windows OK 6/6' in row['peer'] and 'load 0.5–1.5' in row['peer']
    (row,) = run_all.pronostia_rows({**res, 'run': {**run, 'received': 1535000,
                                                    'lossless': False}})
    assert row['met'] == '**no**'
    missing = {'sample_rate_hz': 25600.0, 'args': res['args'],
               'error': 'PRONOSTIA record not found: /d/femto/Bearing1_1.npz'}
    (row,) = run_all.pronostia_rows(missing)
    assert 'not found' in row['measured'] and row['met'] == 'n/a'


def test_memory_per_added_bearing_adds_the_simulator_to_features_and_health():
    sim = {'args': {'transport': 'block', 'rate': 6000.0, 'seconds': 30.0},
           'runs': [{'bearings': 1, 'cpu_cores': 0.02, 'rss_mb': 200.0, 'final_lag_ms': [3.0],
                     'load_avg_start': 0.5, 'load_avg_end': 0.7},
                    {'bearings': 8, 'cpu_cores': 0.12, 'rss_mb': 340.0,
                     'final_lag_ms': [3.0, 8.0], 'load_avg_start': 0.7, 'load_avg_end': 0.9}],
           'rss_mb_per_added_bearing': 20.0}
    fh = {'runs': [], 'per_added_pss_mb': {'features': 25.0, 'health': 10.0},
          'per_added_uss_mb': {'features': 24.0, 'health': 9.0},
          'first_pair_pss_mb': {'features': 300.0, 'health': 200.0}}
    rows = run_all.build_table({'simbearings': {'result': sim, 'returncode': 0},
                                'bearings': {'result': fh, 'returncode': 0}})
    sim_rows = [r for r in rows if 'simulator process' in r['figure']]
    assert sim_rows[1]['measured'] == '0.120 (0.015 per bearing); 340 MB'
    assert 'worst final lag 8 ms' in sim_rows[1]['peer'] and 'load 0.7–0.9' in sim_rows[1]['peer']
    total = rows[-1]
    assert total['measured'] == '55.0 = 20.0 + 25.0 + 10.0' and total['met'] == '**yes**'
    assert 'simulator (RSS)' in total['figure']
    # PSS where the simulator's part measured it
    sim.update(pss_mb_per_added_bearing=12.0, uss_mb_per_added_bearing=11.0)
    total = run_all.build_table({'simbearings': {'result': sim, 'returncode': 0},
                                 'bearings': {'result': fh, 'returncode': 0}})[-1]
    assert total['measured'] == '47.0 = 12.0 + 25.0 + 10.0' and 'simulator (PSS)' in \
        total['figure']
    fh['per_added_pss_mb'] = {'features': 45.0, 'health': 10.0}       # 12 + 45 + 10 > 60
    assert run_all.build_table({'simbearings': {'result': sim, 'returncode': 0},
                                'bearings': {'result': fh, 'returncode': 0}})[-1]['met'] == \
        '**no**'
    # one of the two parts alone: no total
    assert not any('+ features + health' in r['figure']
                   for r in run_all.build_table({'simbearings': {'result': sim,
                                                                 'returncode': 0}}))


def test_the_scale_parts_run_with_the_goals_arguments():
    for name in ('clock24', 'clock4', 'block', 'blockpp', 'simbearings', 'pronostia'):
        script, full, quick = run_all.PARTS[name]
        assert (ROOT / 'bench' / script).exists() and name in run_all.BUILDERS
        assert full != quick

    def arg(args, flag):
        i = args.index(flag)
        vals = []
        for v in args[i + 1:]:
            if v.startswith('--'):
                break
            vals.append(float(v))
        return vals
    c24, c4, blk, bpp = (run_all.PARTS[k][1]
                         for k in ('clock24', 'clock4', 'block', 'blockpp'))
    assert arg(c24, '--rate') == [24000] and arg(c24, '--sets') == [1]
    assert arg(c4, '--rate') == [6000] and arg(c4, '--sets') == [4]
    for full in (c24, c4):
        assert arg(full, '--runs') == [10] and arg(full, '--duration') == [60]
    assert arg(blk, '--rate') == [6000] and max(arg(blk, '--sets')) >= 24
    assert '--per-process' in bpp and '--per-process' not in blk
    assert arg(bpp, '--rate') == [6000] and max(arg(bpp, '--sets')) >= 24
