#!/usr/bin/env python3
"""
CPU per bearing with the block sample transport, and how many bearings are carried.

    python bench/block_cpu.py [--rate 6000] [--sets 1 4 8] [--duration 60] [--block-size 600]
                              [--per-process] [--out x.json]

For each number of bearing sets in ``--sets`` (tried in order until one is not carried):
:func:`pipeline.run_sets` with the simulators on ``sample_transport`` ``block``
(``bearing/accel_block``, ``--block-size`` samples per message) and the feature nodes
taking whichever input arrives. Figures per run: CPU per set (simulator + features +
health, fractions of one core; median, min, max over the sets), each process's share,
memory, whether every set was carried, and the load average at start and end. One
process per node per bearing, as the benchmark's per-sample rows; with ``--per-process``
the bearings share one simulator, one features and one health process (``--bearings``,
as a plant runs many bearings), and a bearing's CPU and memory are its process's divided
by the number of bearings. The sweep stops at the
first number not carried, or before a number whose processes would not fit in the memory
available (estimated from the last run's RSS per set); ``stopped_by`` says which, and why
that number was not carried. Nothing is asserted.
"""
import argparse
from pathlib import Path
import sys

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from common import machine, stats, write_json  # noqa: E402
from pipeline import MAX_LAG_S  # noqa: E402
from pipeline import run_sets  # noqa: E402


def mem_available_mb():
    """Return MemAvailable of /proc/meminfo in MB (None where there is none)."""
    try:
        for line in Path('/proc/meminfo').read_text().splitlines():
            if line.startswith('MemAvailable:'):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return None


def why_not(row):
    """Name what kept a run from being carried (the pipeline's criteria, in its figures)."""
    reasons = []
    if row['intake_missing']:
        reasons.append(f'{row["intake_missing"]} samples missing in the intake')
    if row['windows_ok'] < row['windows']:
        reasons.append(f'windows OK {row["windows_ok"]}/{row["windows"]}')
    if row['sim_lag_ms_max'] >= MAX_LAG_S * 1e3:
        reasons.append(f'a simulator {row["sim_lag_ms_max"]:.0f} ms behind the clock')
    reasons.append(f'{row["sets_carried"]}/{row["n_sets"]} sets carried, CPU '
                   f'{row["cpu_cores_total"]:.2f} cores, load {row["load_avg_end"][0]:.1f}')
    return '; '.join(reasons)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    ap.add_argument('--rate', type=float, default=6000.0)
    ap.add_argument('--sets', type=int, nargs='*', default=[1, 4, 8])
    ap.add_argument('--mem-fraction', type=float, default=0.8,
                    help='do not start sets whose estimated RSS exceeds this share of the '
                         'memory available')
    ap.add_argument('--duration', type=float, default=60.0)
    ap.add_argument('--window-s', type=float, default=10.0)
    ap.add_argument('--block-size', type=int, default=600)
    ap.add_argument('--per-process', action='store_true',
                    help='the bearings share one process per node (--bearings)')
    ap.add_argument('--out', type=Path)
    a = ap.parse_args(argv)
    out = {'benchmark': 'block_cpu', 'machine': machine(), 'args': vars(a), 'runs': []}
    sim = {'sample_transport': 'block', 'block_size': a.block_size}
    out['stopped_by'] = 'list exhausted (every number tried was carried)'
    for n in a.sets:
        prev = out['runs'][-1] if out['runs'] else None
        avail = mem_available_mb()
        if prev and prev.get('rss_mb_total') and avail is not None:
            need = prev['rss_mb_total'] / prev['n_sets'] * n
            if need > a.mem_fraction * avail:
                out['stopped_by'] = (f'memory: {n} sets would need ~{need:.0f} MB RSS, '
                                     f'{avail:.0f} MB available')
                print(f'{n} sets: not started, {out["stopped_by"]}', flush=True)
                break
        try:
            r = run_sets(n, a.rate, a.duration, a.window_s, sim_params=sim,
                         per_process=a.per_process)
        except Exception as exc:  # noqa: BLE001 - reported; larger numbers are not tried
            out['runs'].append({'n_sets': n, 'carried': False,
                                'error': f'{type(exc).__name__}: {exc}'})
            print(f'{n} sets: FAILED {type(exc).__name__}: {exc}', flush=True)
            out['stopped_by'] = f'error at {n} sets: {type(exc).__name__}: {exc}'
            break
        per = {name: stats([s['processes'][name]['cpu_cores'] for s in r['sets']])
               for name in ('simulator', 'features', 'health')}
        rss = {name: stats([s['processes'][name]['rss_mb'] or float('nan') for s in r['sets']])
               for name in ('simulator', 'features', 'health')}
        row = {'n_sets': n, 'carried': r['carried'],
               'sets_carried': sum(1 for s in r['sets'] if s['carried']),
               'cpu_cores_per_set': r['cpu_cores_per_set'], 'cpu_cores_per_process': per,
               'rss_mb_per_process': rss, 'cpu_cores_total': r['cpu_cores_total'],
               'rss_mb_total': sum(p['rss_mb'] or 0.0 for s in r['sets']
                                   for p in s['processes'].values()),
               'windows_ok': sum(s['windows_ok'] for s in r['sets']),
               'windows': sum(s['windows'] for s in r['sets']),
               'intake_missing': sum(s['intake_missing'] or 0 for s in r['sets']),
               'sim_lag_ms_max': max((s['sim_lag_ms'] or 0.0) for s in r['sets']),
               'load_avg_start': r['load_avg_start'], 'load_avg_end': r['load_avg_end']}
        out['runs'].append(row)
        c = row['cpu_cores_per_set']
        print(f'{n} sets: carried {row["carried"]} ({row["sets_carried"]}/{n}), CPU per set '
              f'{c["median"]:.3f} [{c["min"]:.3f}-{c["max"]:.3f}] cores = sim '
              f'{per["simulator"]["median"]:.3f} + features {per["features"]["median"]:.3f} + '
              f'health {per["health"]["median"]:.3f}; windows {row["windows_ok"]}/'
              f'{row["windows"]} OK; load {row["load_avg_start"][0]:.2f} -> '
              f'{row["load_avg_end"][0]:.2f}', flush=True)
        if not r['carried']:
            out['stopped_by'] = f'{n} sets not carried: {why_not(row)}'
            break
    carried = [r['n_sets'] for r in out['runs'] if r['carried']]
    out['max_sets_carried'] = max(carried) if carried else 0
    if a.out:
        write_json(a.out, out)
    return 0


if __name__ == '__main__':
    sys.exit(main())
